// Outputs are written to a temporary name beside the target and renamed over
// it, so a reader never sees half a file and a failed run never corrupts what
// an earlier run wrote.
#pragma once

#include <string>

namespace caldem {

// Throws std::runtime_error naming the path when the file cannot be written.
void write_file_atomically(const std::string& path, const std::string& content);

// Creates the directory (and parents); throws naming the path on failure.
void ensure_directory(const std::string& path);

// A temporary name beside `path`, unique to this process and call, that keeps
// the extension (writers that go by it): "iso.png" -> "iso.png.tmp-<pid>-<n>.png".
// Two runs into one folder never write the same temporary file.
std::string temporary_path(const std::string& path);

// An output folder held by one run: created, tested for writing (an existing
// folder that cannot be written is found here, before any step), and locked
// for the object's lifetime by flock(2) on <dir>/.caldem.lock (removed when
// released), so a second caldem that writes into it stops with a message
// instead of mixing its files with the first's. The lock goes with the
// process: a crash or kill -9 leaves the file but no lock.
class OutputFolderLock {
 public:
  explicit OutputFolderLock(const std::string& dir);
  ~OutputFolderLock();
  OutputFolderLock(const OutputFolderLock&) = delete;
  OutputFolderLock& operator=(const OutputFolderLock&) = delete;
  void release();

 private:
  std::string lock_path_;
  int fd_ = -1;
};

}  // namespace caldem
