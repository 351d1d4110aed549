// ricimaf-sim: where the CSV rows go (a run::RowSink). The rows are formatted (std::to_chars,
// shortest round-trip: about half of a fast run's instructions) by writer threads while the
// integration goes on, and written in order, through a bounded queue of chunks (constant memory).
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <fstream>
#include <algorithm>
#include <iostream>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <string_view>
#include <thread>
#include <utility>
#include <vector>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "ricimaf/io/csv.hpp"
#include "ricimaf/run/loop.hpp"

namespace ricimaf {
namespace cli {

/// Standard output or the --output file, opened by begin() (so nothing is opened before the run's
/// inputs are accepted). row() hands rows to the writer threads in chunks of kChunkRows; a chunk also goes as
/// soon as 20 ms have passed since the last one, and the writer flushes after each chunk that follows a 20 ms
/// pause, so a reader of a pipe sees the rows as they come while a fast run pays neither a system call nor a
/// wake-up per row. finish() (and the destructor, on every return path including a solver failure) writes and
/// flushes everything handed over. A write error is reported by the next row() or finish() as
/// std::runtime_error.
class CsvSink : public run::RowSink {
public:
  static constexpr std::size_t kChunkRows = 64;
  static constexpr std::size_t kMaxChunksQueued = 4; ///< the producer waits beyond this

  /// Writes to `path`, or to standard output when it is empty; nothing is opened until begin().
  explicit CsvSink(std::string path) : path_(std::move(path)) {}

  CsvSink(const CsvSink &) = delete;
  CsvSink &operator=(const CsvSink &) = delete;
  ~CsvSink() override {
    try {
      finish();
    } catch (...) {
      // the error was (or could not be) reported; nothing else to do in a destructor
    }
  }

  /// Opens the output (see open_output()), starts the writers and hands them the header line
  /// first (flushed as soon as it is written, before any row). \throws BadInput when the output
  /// cannot be opened.
  void begin(const std::vector<run::ColumnInfo> &columns, std::size_t) override {
    open_output();
    columns_ = columns.size();
    header_.clear();
    for (const run::ColumnInfo &c : columns)
      header_ += (header_.empty() ? "" : ",") + c.name;
    row_chars_ = io::csv_row_chars(columns_);
    current_.reserve(kChunkRows * columns_);
    // Two writers: one formats while the other writes, or both format while the integration
    // goes on (measured on 2 cores, the whole rk process on bench10: 5.6-5.8 ms median with two,
    // 5.9-6.2 with one, 8.8 formatting in the main thread). One where there is a single core.
    const unsigned n = std::thread::hardware_concurrency() > 1 ? 2 : 1;
    for (unsigned i = 0; i < n; ++i)
      workers_.emplace_back([this] { write_loop(); });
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

  /// Writes everything handed over, flushes, stops the writer thread; rethrows a write error.
  void finish() override {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      // nothing handed over, so no writer truncates: the old content goes all the same
      if (queued_ == 0 && truncate_fd_ >= 0 && !truncate_now()) failed_ = true;
    }
    if (workers_.empty()) {
      rethrow();
      return;
    }
    hand_over(true);
    for (std::thread &w : workers_)
      w.join();
    workers_.clear();
    os().flush();
    if (!os()) failed_ = true;
    rethrow();
  }

private:
  static constexpr const char *kWriteFailed = "writing the trajectory failed (disk full or output closed?)";

  /// Opens path_ (nothing for standard output). \throws BadInput when it cannot be opened.
  ///
  /// An existing, non-empty regular file is opened without truncating it, together with a
  /// descriptor of the same file, through which the first writer truncates it just before the
  /// header (freeing the old file's blocks took 0.4-0.6 ms of a 5 ms run on the main thread,
  /// docs/performance.md); finish() truncates it if no header was written. Everything else (a new
  /// file, a FIFO, a device, a file it may not read) is opened for writing as usual: truncated at
  /// once, and a FIFO waits for its reader in the open, as with the shell's `>`.
  void open_output() {
    const std::string &path = path_;
    std::unique_ptr<std::ofstream> file;
    int truncate_fd = -1;
    if (!path.empty()) {
      struct stat before {};
      if (::stat(path.c_str(), &before) == 0 && S_ISREG(before.st_mode) && before.st_size > 0) {
        // a regular file: opening it does not block; the descriptor must be the file stat saw
        const int fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
        struct stat st {};
        if (fd >= 0 && ::fstat(fd, &st) == 0 && st.st_dev == before.st_dev && st.st_ino == before.st_ino) {
          file = std::make_unique<std::ofstream>(path, std::ios::binary | std::ios::in | std::ios::out);
          if (*file) truncate_fd = fd;
        }
        if (truncate_fd < 0 && fd >= 0) ::close(fd);
      }
      if (truncate_fd < 0) {
        file = std::make_unique<std::ofstream>(path, std::ios::binary | std::ios::trunc);
        if (!*file) throw BadInput("cannot open the output file '" + path + "' for writing");
      }
    }
    file_ = std::move(file);
    truncate_fd_ = truncate_fd;
  }

  std::ostream &os() { return file_ ? *file_ : std::cout; }

  void rethrow() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (failed_) throw std::runtime_error(kWriteFailed);
  }

  /// Queues the current chunk (if any) and, with last, the end marker.
  void hand_over(bool last) {
    std::unique_lock<std::mutex> lock(mutex_);
    if (failed_) {
      current_.clear();
      if (!last) throw std::runtime_error(kWriteFailed);
    }
    if (!current_.empty()) {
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

  /// A writer: takes the oldest job, formats it, and writes it when every older job is out. The
  /// first job (sequence 0) truncates an existing file first (see open()); the header is flushed
  /// at once, rows after a 20 ms pause. After a failure nothing more is written (no gaps, nothing
  /// over old content).
  void write_loop() {
    std::vector<char> text;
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
      char *p = nullptr;
      try {
        if (job.header) {
          text.resize(header_.size() + 1);
          p = std::copy(header_.begin(), header_.end(), text.data());
          *p++ = '\n';
        } else {
          const std::size_t rows = job.rows.size() / columns_;
          text.resize(rows * row_chars_);
          p = text.data();
          for (std::size_t k = 0; k < rows; ++k)
            p = io::put_csv_values(p, job.rows.data() + k * columns_, columns_), *p++ = '\n';
        }
      } catch (...) { // out of memory: reported as a write failure, the job is lost
        text.clear();
        p = text.data();
        std::lock_guard<std::mutex> lock(mutex_);
        failed_ = true;
      }
      std::unique_lock<std::mutex> lock(mutex_);
      turn_.wait(lock, [this, &job] { return written_ == job.seq; });
      bool bad = failed_;
      lock.unlock(); // only this writer writes until written_ moves on
      if (!bad && job.seq == 0 && truncate_fd_ >= 0) bad = !truncate_now();
      if (!bad) {
        os().write(text.data(), std::streamsize(p - text.data()));
        const auto now = std::chrono::steady_clock::now();
        if (job.header || now - last_flush_ >= std::chrono::milliseconds(20)) {
          os().flush();
          last_flush_ = now;
        }
        bad = !os();
      }
      lock.lock();
      ++written_;
      if (bad) failed_ = true;
      if (!job.header && spare_.size() < kMaxChunksQueued) spare_.push_back(std::move(job.rows));
      lock.unlock();
      turn_.notify_all();
    }
  }

  /// Truncates the existing file open() kept a descriptor of, and closes that descriptor.
  bool truncate_now() {
    const bool ok = ::ftruncate(truncate_fd_, 0) == 0;
    ::close(truncate_fd_);
    truncate_fd_ = -1;
    return ok;
  }

  struct Job {
    std::size_t seq = 0;      ///< position in the output
    std::vector<double> rows; ///< a chunk of rows (columns_ values each), or
    bool header = false;      ///< the header line
  };

  std::string path_;
  std::size_t columns_ = 0, row_chars_ = 0;
  std::string header_;
  std::unique_ptr<std::ofstream> file_;
  int truncate_fd_ = -1;        ///< an existing file opened without truncation (-1: none)
  std::vector<double> current_; ///< the chunk being filled (producer only)
  std::chrono::steady_clock::time_point last_handoff_ = std::chrono::steady_clock::now();
  std::mutex mutex_;
  std::condition_variable ready_, space_, turn_;
  std::deque<Job> queue_;                  ///< jobs to write, in sequence order
  std::vector<std::vector<double>> spare_; ///< written chunks, reused (no allocation per chunk)
  std::size_t queued_ = 0;                 ///< jobs handed over (producer, under mutex_)
  std::size_t written_ = 0;                ///< jobs written, in order (under mutex_)
  /// the last flush (used by the writer whose turn it is)
  std::chrono::steady_clock::time_point last_flush_ = std::chrono::steady_clock::now();
  bool done_ = false, failed_ = false;
  std::vector<std::thread> workers_;
};

} // namespace cli
} // namespace ricimaf
