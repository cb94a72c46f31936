#pragma once
// The one write path of the project: every file mpc-sim and the planner write (scenarios, the
// autosave, run CSVs, summaries, studies, shards, merges, missions, comparisons, PNG and SVG
// exports) goes through AtomicFile or writeFileAtomically below. See docs/files-and-faults.md.
#include <cstddef>
#include <string>
#include <string_view>

namespace mpc {

// Whether `path` can be written as the atomic writers will write it, checked before any work
// (a long run must not be computed for an output that cannot be written). Nothing is left
// behind: an existing file is opened without truncation, a new one is created and removed; a
// FIFO is not opened at all (closing it would end its reader's input).
// On failure returns false with the cause, naming the missing folder or the file and the
// system's reason for that very path, e.g. `folder "out/runs" does not exist`.
bool checkWritable(const std::string& path, std::string* error);

// Why writing `path` failed, for the atomic writers' messages: the system's reason for the
// final path when it cannot be opened for writing (a temporary file's error, e.g. "No such
// file or directory" for /proc/version, would mislead), else `fallback`.
std::string writeFailure(const std::string& path, const std::string& fallback);

// Whether a written file is forced to the disk before it replaces the old one.
enum class FileSync {
  Durable,  // the data and the rename are on the disk when commit() returns (an operator's own work)
  // Not forced: a power cut soon after may lose the new file (never leave half of one in its
  // place on a journalling file system). For outputs that running the same command again
  // reproduces; forcing one costs milliseconds on a quiet disk and tens on a busy one.
  Reproducible,
};

// A file written beside its final path and renamed over it by commit(): a reader sees the old
// file or the whole new one, and a failed write, sync or close (a full disk) leaves the old file
// as it was. A symbolic link is written through to its target. An existing file keeps its
// permissions; a new one gets 0666 less the umask. A folder that refuses the temporary file
// refuses the write: writing in place would lose the old file on a failure.
// A target that is not a regular file is never replaced: a character device (/dev/null, a
// terminal) is written in place, a FIFO in place when it has a reader (refused at once
// otherwise, never waited for), a socket or block device refused.
// Destroyed before commit(), it leaves nothing behind and the old file untouched.
class AtomicFile {
 public:
  AtomicFile(const std::string& path, FileSync sync);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  bool open(std::string* error);
  bool write(const char* data, std::size_t size);  // false once any write failed
  bool write(std::string_view text) { return write(text.data(), text.size()); }
  bool commit(std::string* error);

 private:
  bool fail(std::string* error, int errorNumber);
  bool refuse(std::string* error, const std::string& why);
  bool openSpecial(unsigned mode, std::string* error);
  void discard();

  std::string path_, target_, temporary_;
  FileSync sync_;
  int fd_ = -1;
  int writeErrno_ = 0;
  bool special_ = false;  // a device or FIFO, written in place
};

// The whole of `text` through an AtomicFile; on failure false with the cause in *error
// ("cannot write "PATH": No space left on device").
bool writeFileAtomically(const std::string& path, std::string_view text, FileSync sync, std::string* error);

// Opens `path` for reading only if it is a regular file: a FIFO or a device is refused by name at
// once (opening a FIFO would wait for a writer, reading a device may never end). Returns the
// descriptor (the caller closes it) or -1 with the cause in *error ("... is a FIFO (named pipe),
// not a file").
int openRegularForReading(const std::string& path, std::string* error);
// The regular file `path`, read to its end or until more than `maxBytes` were read (the caller
// then refuses it as too large, naming its own limit).
bool readRegularFile(const std::string& path, std::size_t maxBytes, std::string* text, std::string* error);
// "" when `path` is a regular file (or does not exist: the caller's open names that), else why
// it is not read ("is a FIFO (named pipe), not a file"), without opening it.
std::string notARegularFile(const std::string& path);

}  // namespace mpc
