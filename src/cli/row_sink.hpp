// ricimaf-sim: where the CSV rows go. The rows are formatted (std::to_chars, shortest round-trip:
// about half of a fast run's instructions) by writer threads while the integration goes on, and
// written in order, through a bounded queue of chunks (constant memory).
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

namespace ricimaf {
namespace cli {

/// Standard output or the --output file. row() hands rows to the writer threads in chunks of
/// kChunkRows; a chunk also goes as soon as 20 ms have passed since the last one, and the writer
/// flushes after each chunk that follows a 20 ms pause, so a reader of a pipe sees the rows as
/// they come while a fast run pays neither a system call nor a wake-up per row. finish() (and the
/// destructor, on every return path including a solver failure) writes and flushes everything
/// handed over. A write error is reported by the next row() or finish() as std::runtime_error.
class RowSink {
public:
  static constexpr std::size_t kChunkRows = 64;
  static constexpr std::size_t kMaxChunksQueued = 4; ///< the producer waits beyond this

  /// Throws `BadInputError` (constructed from the message) when the file cannot be opened.
  ///
  /// An existing, non-empty regular file is opened without truncating it, together with a
  /// descriptor of the same file, through which the first writer truncates it just before the
  /// header (freeing the old file's blocks took 0.4-0.6 ms of a 5 ms run on the main thread,
  /// docs/performance.md); finish() truncates it if no header was written. Everything else (a new
  /// file, a FIFO, a device, a file it may not read) is opened for writing as usual: truncated at
  /// once, and a FIFO waits for its reader in the open, as with the shell's `>`.
  template <typename BadInputError>
  static std::unique_ptr<RowSink> open(const std::string &path) {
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
        if (!*file) throw BadInputError("cannot open the output file '" + path + "' for writing");
      }
    }
    return std::unique_ptr<RowSink>(new RowSink(std::move(file), truncate_fd));
  }

  RowSink(const RowSink &) = delete;
  RowSink &operator=(const RowSink &) = delete;
  ~RowSink() {
    try {
      finish();
    } catch (...) {
      // the error was (or could not be) reported; nothing else to do in a destructor
    }
  }

  /// The header line: handed to the writers first, and flushed as soon as it is written (before
  /// any row). A write error is reported by the next row() or finish().
  void header() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      queue_.push_back({queued_++, {}, true});
    }
    ready_.notify_one();
  }

  void row(const TrajectoryRow &r) {
    current_.push_back(r);
    const auto now = std::chrono::steady_clock::now();
    if (current_.size() == kChunkRows || now - last_handoff_ >= std::chrono::milliseconds(20)) {
      hand_over(false);
      last_handoff_ = now;
    }
  }

  /// Writes everything handed over, flushes, stops the writer thread; rethrows a write error.
  void finish() {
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

  RowSink(std::unique_ptr<std::ofstream> file, int truncate_fd)
      : file_(std::move(file)), truncate_fd_(truncate_fd) {
    current_.reserve(kChunkRows);
    // Two writers: one formats while the other writes, or both format while the integration
    // goes on (measured on 2 cores, the whole rk process on bench10: 5.6-5.8 ms median with two,
    // 5.9-6.2 with one, 8.8 formatting in the main thread). One where there is a single core.
    const unsigned n = std::thread::hardware_concurrency() > 1 ? 2 : 1;
    for (unsigned i = 0; i < n; ++i)
      workers_.emplace_back([this] { write_loop(); });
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
      current_.reserve(kChunkRows);
    }
    if (last) done_ = true;
    lock.unlock();
    if (last)
      ready_.notify_all();
    else
      ready_.notify_one();
  }

  std::vector<TrajectoryRow> take_spare() {
    if (spare_.empty()) return {};
    std::vector<TrajectoryRow> v = std::move(spare_.back());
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
          const std::string_view h = io::csv_header();
          text.resize(h.size() + 1);
          p = std::copy(h.begin(), h.end(), text.data());
          *p++ = '\n';
        } else {
          text.resize(job.rows.size() * (io::kCsvRowChars + 1));
          p = text.data();
          for (const TrajectoryRow &r : job.rows)
            p = io::put_csv_row(p, r), *p++ = '\n';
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
    std::size_t seq = 0;             ///< position in the output
    std::vector<TrajectoryRow> rows; ///< a chunk of rows, or
    bool header = false;             ///< the header line
  };

  std::unique_ptr<std::ofstream> file_;
  int truncate_fd_ = -1;               ///< an existing file opened without truncation (-1: none)
  std::vector<TrajectoryRow> current_; ///< the chunk being filled (producer only)
  std::chrono::steady_clock::time_point last_handoff_ = std::chrono::steady_clock::now();
  std::mutex mutex_;
  std::condition_variable ready_, space_, turn_;
  std::deque<Job> queue_;                         ///< jobs to write, in sequence order
  std::vector<std::vector<TrajectoryRow>> spare_; ///< written chunks, reused (no allocation per chunk)
  std::size_t queued_ = 0;                        ///< jobs handed over (producer, under mutex_)
  std::size_t written_ = 0;                       ///< jobs written, in order (under mutex_)
  /// the last flush (used by the writer whose turn it is)
  std::chrono::steady_clock::time_point last_flush_ = std::chrono::steady_clock::now();
  bool done_ = false, failed_ = false;
  std::vector<std::thread> workers_;
};

} // namespace cli
} // namespace ricimaf
