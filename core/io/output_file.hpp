#pragma once
// Checks and reports for the files the core writes atomically (run and summary CSV), and the
// atomic writer of run files.
#include <cstddef>
#include <string>

namespace mpc {

// Whether `path` can be written as the atomic writers will write it, checked before any work
// (a long run must not be computed for an output that cannot be written). Nothing is left
// behind: an existing file is opened without truncation, a new one is created and removed.
// On failure returns false with the cause, naming the missing folder or the file and the
// system's reason for that very path, e.g. `folder "out/runs" does not exist`.
bool checkWritable(const std::string& path, std::string* error);

// Why writing `path` failed, for the atomic writers' messages: the system's reason for the
// final path when it cannot be opened for writing (a temporary file's error, e.g. "No such
// file or directory" for /proc/version, would mislead), else `fallback`.
std::string writeFailure(const std::string& path, const std::string& fallback);

// Whether a written file is forced to the disk before it replaces the old one.
enum class FileSync {
  Durable,  // the data is on the disk when commit() returns (an operator's own exports)
  // Not forced: a power cut soon after may lose the new file (never leave half of one in its
  // place on a journalling file system). For outputs that running the same command again
  // reproduces; forcing one costs milliseconds on a quiet disk and tens on a busy one.
  Reproducible,
};

// A file written beside its final path and renamed over it by commit(): a reader sees the old
// file or the whole new one. A symbolic link is written through to its target. An existing
// file keeps its permissions; a new one gets 0666 less the umask. Where the folder refuses new
// files but the file itself is writable, the file is written in place (as checkWritable allows).
// Destroyed before commit(), it leaves nothing behind and the old file untouched.
class AtomicFile {
 public:
  AtomicFile(const std::string& path, FileSync sync);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  bool open(std::string* error);
  bool write(const char* data, std::size_t size);  // false once any write failed
  bool commit(std::string* error);

 private:
  bool fail(std::string* error, int errorNumber);
  void discard();

  std::string path_, target_, temporary_;
  FileSync sync_;
  int fd_ = -1;
  int writeErrno_ = 0;
  bool inPlace_ = false;
};

}  // namespace mpc
