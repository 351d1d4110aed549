// ricimaf-sim: where the CSV rows go (a run::RowSink). The rows are formatted (std::to_chars,
// shortest round-trip: about half of a fast run's instructions) by writer threads while the
// integration goes on, and written in order, through a bounded queue of chunks (constant memory).
// Each chunk is whole rows, written with write(2) until all of it is out, so the output ends on a
// row boundary whatever stops the run: the end, a solver failure, a stop signal (common.hpp), a
// write error (the file is cut back to the last whole row). docs/reliability.md, "Output".
// CsvSink(path, 0) has no writer thread: the thread calling row() formats and writes each chunk,
// with the same fault handling; ricimaf-bench csv compares the two (docs/performance.md, "The CSV
// writer threads": they shorten a long run's critical path by 40 % where a core is free).
#pragma once

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <deque>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include "ricimaf/io/csv.hpp"
#include "ricimaf/run/loop.hpp"

#include "common.hpp"

namespace ricimaf {
namespace cli {

/// Writing the output failed part-way (exit 1): the message names the output, the system's reason
/// and the whole rows kept.
struct OutputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The reader of standard output or of a FIFO went away (EPIPE, SIGPIPE ignored): the run ends
/// quietly with kOutputClosed, as it would by SIGPIPE.
struct OutputClosed : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Standard output or the --output file, opened by begin() (so nothing is opened before the run's
/// inputs are accepted). row() hands rows to the writer threads in chunks of kChunkRows; a chunk also goes as
/// soon as 20 ms have passed since the last one, so a reader of a pipe sees the rows as they come while a
/// fast run pays neither a system call nor a wake-up per row. Each chunk is written whole by write(2)
/// (no user-space buffer: what is written is flushed). finish() (and the destructor, on every return path
/// including a solver failure) writes everything handed over. A write error is reported by the next row()
/// or finish() as OutputError (OutputClosed for EPIPE).
class CsvSink : public run::RowSink {
public:
  static constexpr std::size_t kChunkRows = 64;
  static constexpr std::size_t kMaxChunksQueued = 4; ///< the producer waits beyond this

  /// Writes to `path`, or to standard output when it is empty; nothing is opened until begin().
  /// `writers`: the writer threads; -1 (the default) two where there is more than one core, else
  /// one; 0 formats and writes each chunk in the thread that calls row() (ricimaf-bench csv
  /// compares them, docs/performance.md).
  explicit CsvSink(std::string path, int writers = -1) : path_(std::move(path)), writers_(writers) {}

  CsvSink(const CsvSink &) = delete;
  CsvSink &operator=(const CsvSink &) = delete;
  ~CsvSink() override {
    try {
      finish();
    } catch (...) {
      // the error was (or could not be) reported; nothing else to do in a destructor
    }
  }

  /// Checks the planned size, opens the output (see open_output()), starts the writers and hands
  /// them the header line first. \throws BadInput when the run plans more than commands::kMaxOutputBytes or
  /// the output cannot be opened, is an input file or is locked by another process.
  void begin(const std::vector<run::ColumnInfo> &columns, std::size_t planned_rows) override {
    columns_ = columns.size();
    header_.clear();
    for (const run::ColumnInfo &c : columns)
      header_ += (header_.empty() ? "" : ",") + c.name;
    row_chars_ = io::csv_row_chars(columns_);
    check_planned_size(planned_rows);
    open_output();
    rows_in_flight(); // a stop signal now ends the run between two rows (common.hpp)
    current_.reserve(kChunkRows * columns_);
    // Two writers: one formats while the other writes, or both format while the integration
    // goes on (measured on 2 cores, the whole rk process on bench10: 5.6-5.8 ms median with two,
    // 5.9-6.2 with one, 8.8 formatting in the main thread). One where there is a single core.
    const unsigned n = writers_ >= 0 ? unsigned(writers_) : std::thread::hardware_concurrency() > 1 ? 2 : 1;
    running_ = true;
    if (n == 0) {
      Job header{queued_++, {}, true};
      write_job(header);
      return;
    }
    {
      BlockStopSignals block; // the writers never run the signal handler
      for (unsigned i = 0; i < n; ++i)
        workers_.emplace_back([this] { write_loop(); });
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      queue_.push_back({queued_++, {}, true});
    }
    ready_.notify_one();
  }

  /// One row of columns.size() values.
  void row(const double *values) override {
    current_.insert(current_.end(), values, values + columns_);
    const auto now = std::chrono::steady_clock::now();
    if (current_.size() == kChunkRows * columns_ || now - last_handoff_ >= std::chrono::milliseconds(20)) {
      hand_over(false);
      last_handoff_ = now;
    }
  }

  /// Writes everything handed over, stops the writer threads, closes the file; rethrows a write
  /// error.
  void finish() override {
    if (!running_) {
      rethrow();
      return;
    }
    hand_over(true);
    for (std::thread &w : workers_)
      w.join();
    workers_.clear();
    running_ = false;
    if (fd_ >= 0 && fd_ != STDOUT_FILENO) {
      const int fd = fd_;
      fd_ = -1;
      if (::close(fd) != 0) {
        const int err = errno;
        fail_with(err, "closing it failed: " + std::string(std::strerror(err)) + "; " + rows_text(rows_) +
                           " were written before");
      }
    }
    rethrow();
  }

  /// Whole rows written so far (after finish(): all of them, unless a write failed).
  long rows_written() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return rows_;
  }

private:
  struct Job {
    std::size_t seq = 0;      ///< position in the output
    std::vector<double> rows; ///< a chunk of rows (columns_ values each), or
    bool header = false;      ///< the header line
  };

  /// "the output file 'x'" or "standard output".
  std::string output_name() const {
    return path_.empty() ? std::string("standard output") : "the output file '" + path_ + "'";
  }

  static std::string rows_text(long rows) {
    return std::to_string(rows) + (rows == 1 ? " whole row" : " whole rows");
  }

  /// \throws BadInput when the header and planned_rows rows at their widest exceed
  /// commands::kMaxOutputBytes (the bound the Python binding applies too).
  void check_planned_size(std::size_t planned_rows) const {
    const std::string excess =
        commands::planned_output_excess(header_.size(), columns_, row_chars_, planned_rows);
    if (!excess.empty()) throw BadInput(excess);
  }

  /// Opens path_ (standard output when empty). \throws BadInput when it cannot be opened (with
  /// the system's reason), is one of the run's input files (compared by device and inode, so also
  /// through links), or is a regular file another process holds a lock on (flock; each run locks
  /// its --output file until it ends).
  ///
  /// The file is opened without O_TRUNC, so a refused output keeps its content; a regular file is
  /// truncated by the first writer just before the header (freeing the old file's blocks took
  /// 0.4-0.6 ms of a 5 ms run on the main thread, docs/performance.md). A FIFO waits for its
  /// reader in the open, as with the shell's `>`; a device is written as it is.
  void open_output() {
    int fd = STDOUT_FILENO;
    if (!path_.empty()) {
      fd = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC | O_NOCTTY, 0666);
      if (fd < 0) {
        const int err = errno;
        std::string why = std::strerror(err);
        if (err == ENOENT) {
          const std::size_t slash = path_.find_last_of('/');
          if (slash != std::string::npos)
            why += " (no directory '" + path_.substr(0, slash == 0 ? 1 : slash) + "')";
        }
        throw BadInput("cannot open " + output_name() + " for writing: " + why);
      }
    }
    struct stat st {};
    if (::fstat(fd, &st) != 0) {
      const int err = errno;
      if (fd != STDOUT_FILENO) ::close(fd);
      throw BadInput("cannot use " + output_name() + ": " + std::strerror(err));
    }
    regular_ = S_ISREG(st.st_mode);
    if (regular_) {
      for (const auto &input : input_files()) {
        struct stat in {};
        if (::stat(input.second.c_str(), &in) == 0 && in.st_dev == st.st_dev && in.st_ino == st.st_ino) {
          if (fd != STDOUT_FILENO) ::close(fd);
          throw BadInput(output_name() + " is the input file given as " + input.first + " ('" + input.second +
                         "'); refusing to overwrite an input: write the CSV elsewhere");
        }
      }
      if (fd != STDOUT_FILENO && ::flock(fd, LOCK_EX | LOCK_NB) != 0) {
        const int err = errno;
        ::close(fd);
        throw BadInput(output_name() + " is in use: " +
                       (err == EWOULDBLOCK
                            ? std::string("another process is writing it (it holds a lock on it)")
                            : "cannot lock it: " + std::string(std::strerror(err))));
      }
      if (fd == STDOUT_FILENO) {
        const off_t at = ::lseek(fd, 0, SEEK_CUR);
        start_ = at > 0 ? at : 0;
      } else {
        truncate_first_ = st.st_size > 0;
      }
    }
    fd_ = fd;
  }

  void rethrow() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (error_.empty()) return;
    if (closed_) throw OutputClosed(error_);
    throw OutputError(error_);
  }

  /// Records a failure (the first one counts). Called by the writer whose turn it is, or by
  /// finish() after the writers are done.
  void fail_with(int err, const std::string &what) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!error_.empty()) return;
    closed_ = err == EPIPE;
    error_ = "writing " + output_name() + " failed: " + what;
  }

  /// Queues the current chunk (if any) and, with last, the end marker.
  void hand_over(bool last) {
    std::unique_lock<std::mutex> lock(mutex_);
    if (!error_.empty()) {
      current_.clear();
      if (!last) {
        lock.unlock();
        rethrow();
      }
    }
    if (!current_.empty() && workers_.empty()) { // no writer threads: this thread writes the chunk
      Job job{queued_++, std::move(current_), false};
      lock.unlock();
      write_job(job);
      lock.lock();
      current_ = take_spare();
      current_.reserve(kChunkRows * columns_);
    } else if (!current_.empty()) {
      space_.wait(lock, [this] { return queue_.size() < kMaxChunksQueued; });
      queue_.push_back({queued_++, std::move(current_), false});
      current_ = take_spare();
      current_.reserve(kChunkRows * columns_);
    }
    if (last) done_ = true;
    lock.unlock();
    if (last)
      ready_.notify_all();
    else
      ready_.notify_one();
  }

  std::vector<double> take_spare() {
    if (spare_.empty()) return {};
    std::vector<double> v = std::move(spare_.back());
    spare_.pop_back();
    v.clear();
    return v;
  }

  /// Writes n bytes at p to fd_, as many write(2) calls as it takes. \return 0, or the errno of
  /// the call that failed; `done` is the number of bytes written either way.
  int write_all(const char *p, std::size_t n, std::size_t &done) const {
    done = 0;
    while (done < n) {
      const ssize_t w = ::write(fd_, p + done, n - done);
      if (w < 0) {
        if (errno == EINTR) continue;
        return errno;
      }
      if (w == 0) return EIO;
      done += std::size_t(w);
    }
    return 0;
  }

  /// A writer: takes the oldest job, formats it, and writes it when every older job is out. The
  /// first job (sequence 0, the header) truncates an existing file first (see open_output()). After
  /// a failure nothing more is written (no gaps, nothing over old content).
  void write_loop() {
    for (;;) {
      Job job;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        ready_.wait(lock, [this] { return !queue_.empty() || done_; });
        if (queue_.empty()) return; // done_ and nothing left
        job = std::move(queue_.front());
        queue_.pop_front();
      }
      space_.notify_one();
      write_job(job);
    }
  }

  /// Formats `job` and writes it when every older job is out (by a writer thread, or by the
  /// thread calling row() when there is none).
  void write_job(Job &job) {
    thread_local std::vector<char> text;
    thread_local std::vector<std::size_t> ends; // where each row of the job ends in text
    std::size_t size = 0;
    bool formatted = true;
    try {
      ends.clear();
      if (job.header) {
        text.resize(header_.size() + 1);
        char *p = std::copy(header_.begin(), header_.end(), text.data());
        *p++ = '\n';
        size = std::size_t(p - text.data());
      } else {
        const std::size_t rows = job.rows.size() / columns_;
        text.resize(rows * row_chars_);
        char *p = text.data();
        for (std::size_t k = 0; k < rows; ++k) {
          p = io::put_csv_values(p, job.rows.data() + k * columns_, columns_), *p++ = '\n';
          ends.push_back(std::size_t(p - text.data()));
        }
        size = std::size_t(p - text.data());
      }
    } catch (...) {
      formatted = false; // out of memory
    }
    std::unique_lock<std::mutex> lock(mutex_);
    turn_.wait(lock, [this, &job] { return written_ == job.seq; });
    const bool skip = !error_.empty();
    lock.unlock(); // only this writer writes until written_ moves on
    if (!skip) {
      if (!formatted)
        fail_with(ENOMEM, "out of memory formatting the rows; " + kept_text(0, job));
      else if (job.seq == 0 && truncate_first_ && ::ftruncate(fd_, 0) != 0)
        fail_with(errno, "cannot truncate it: " + std::string(std::strerror(errno)) + "; nothing written");
      else
        write_text(text.data(), size, ends, job);
    }
    lock.lock();
    ++written_;
    if (!job.header && spare_.size() < kMaxChunksQueued) spare_.push_back(std::move(job.rows));
    lock.unlock();
    turn_.notify_all();
  }

  /// Writes one job's text; on an error, cuts a regular file back to the last whole row and
  /// records what was kept.
  void write_text(const char *text, std::size_t size, const std::vector<std::size_t> &ends, const Job &job) {
    std::size_t done = 0;
    const int err = write_all(text, size, done);
    if (err == 0) {
      std::lock_guard<std::mutex> lock(mutex_);
      bytes_ += size;
      rows_ += long(ends.size());
      if (!job.header) last_first_ = job.rows[(ends.size() - 1) * columns_];
      header_written_ = header_written_ || job.header;
      return;
    }
    if (err == EPIPE) {
      fail_with(err, "the reader went away (EPIPE)");
      return;
    }
    // whole rows of this job that are out, and where the last of them ends
    std::size_t whole = 0, boundary = 0;
    if (job.header) {
      boundary = done == size ? size : 0;
    } else {
      while (whole < ends.size() && ends[whole] <= done)
        boundary = ends[whole++];
    }
    std::string tail;
    if (done > boundary) {
      if (regular_ && ::ftruncate(fd_, off_t(start_ + bytes_ + boundary)) == 0)
        tail = "; the part of a row after them was cut off";
      else
        tail = "; " + std::to_string(done - boundary) + " bytes of the next row follow them (" +
               (regular_ ? "truncating failed: " + std::string(std::strerror(errno))
                         : std::string("not a file")) +
               ")";
    }
    fail_with(err, std::string(std::strerror(err)) + "; " + kept_text(whole, job) + tail);
  }

  /// What the output holds after `whole` more rows of `job` (the rows before it were all written).
  std::string kept_text(std::size_t whole, const Job &job) const {
    std::lock_guard<std::mutex> lock(mutex_);
    const long rows = rows_ + long(whole);
    if (!header_written_ && !(job.header && whole > 0)) return "nothing was written";
    double last = last_first_;
    if (!job.header && whole > 0) last = job.rows[(whole - 1) * columns_];
    const std::string first = header_.substr(0, header_.find(','));
    return "it holds the header and " + rows_text(rows) +
           (rows > 0 ? " (the last at " + first + " = " + num(last) + ")" : std::string());
  }

  std::string path_;
  std::size_t columns_ = 0, row_chars_ = 0;
  std::string header_;
  int fd_ = -1;
  bool regular_ = false;        ///< the output is a regular file (it can be truncated)
  bool truncate_first_ = false; ///< an existing file with content, truncated before the header
  off_t start_ = 0;             ///< where this run's output starts in it (standard output: its offset)
  std::vector<double> current_; ///< the chunk being filled (producer only)
  std::chrono::steady_clock::time_point last_handoff_ = std::chrono::steady_clock::now();
  mutable std::mutex mutex_;
  std::condition_variable ready_, space_, turn_;
  std::deque<Job> queue_;                  ///< jobs to write, in sequence order
  std::vector<std::vector<double>> spare_; ///< written chunks, reused (no allocation per chunk)
  std::size_t queued_ = 0;                 ///< jobs handed over (producer, under mutex_)
  std::size_t written_ = 0;                ///< jobs written, in order (under mutex_)
  // what is out (under mutex_): bytes and whole rows after the header, the last row's first value
  std::size_t bytes_ = 0;
  long rows_ = 0;
  double last_first_ = 0.0;
  bool header_written_ = false;
  bool done_ = false;
  std::string error_;   ///< the first failure (empty: none)
  bool closed_ = false; ///< that failure is EPIPE
  std::vector<std::thread> workers_;
  int writers_ = -1;     ///< the writer threads asked for (see the constructor)
  bool running_ = false; ///< begun and not finished
};

} // namespace cli
} // namespace ricimaf
