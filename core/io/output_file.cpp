#include "core/io/output_file.hpp"

#include <atomic>
#include <cerrno>
#include <climits>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <ctime>

#include <QFileInfo>
#include <fcntl.h>
#include <pthread.h>
#include <sys/stat.h>
#include <unistd.h>

namespace mpc {

namespace {

// What a non-regular file is, for messages; "" for a regular file.
std::string kindOf(unsigned mode) {
  if (S_ISDIR(mode)) return "a folder";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  if (!S_ISREG(mode)) return "not a regular file";
  return {};
}

// errno of opening `path` for writing (0 when it opens); creates and removes it if missing.
// O_NONBLOCK: a FIFO never reaches here (see checkWritable), but a device must not wait either.
int openError(const std::string& path, bool exists) {
  const int fd = exists ? ::open(path.c_str(), O_WRONLY | O_APPEND | O_NONBLOCK | O_NOCTTY | O_CLOEXEC)
                        : ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) return errno;
  ::close(fd);
  if (!exists) ::unlink(path.c_str());
  return 0;
}

// Whether a new file can be made beside `path`, as the atomic writers make their temporary one.
bool folderTakesNewFiles(const std::string& path) {
  std::string name = path + ".check-XXXXXX";
  const int fd = ::mkstemp(name.data());
  if (fd < 0) return false;
  ::close(fd);
  ::unlink(name.c_str());
  return true;
}

std::string folderOf(const std::string& path) { return QFileInfo(QString::fromStdString(path)).path().toStdString(); }

std::string noNewFiles(const std::string& path) {
  return "cannot write \"" + path + "\": folder \"" + folderOf(path) +
         "\" does not accept new files, and one is needed to replace the file safely";
}

// Why an existing non-regular output is not written, "" when it is (a character device, a FIFO).
std::string refusedSpecial(const std::string& path, unsigned mode) {
  if (S_ISDIR(mode)) return "cannot write \"" + path + "\": it is a folder";
  if (S_ISSOCK(mode) || S_ISBLK(mode))
    return "cannot write \"" + path + "\": it is " + kindOf(mode) + ", not a file (not replaced, not written)";
  return {};
}

// A write to a FIFO whose reader left raises SIGPIPE, which would end the program without a
// word: blocked around the write, and a pending one consumed, so the write reports EPIPE.
ssize_t writeWithoutSigpipe(int fd, const char* data, std::size_t size) {
  sigset_t pipe, old;
  sigemptyset(&pipe);
  sigaddset(&pipe, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipe, &old);
  const ssize_t written = ::write(fd, data, size);
  const int saved = errno;
  // Raised with EPIPE, and also with a partial write when the reader left midway.
  sigset_t pending;
  if (sigpending(&pending) == 0 && sigismember(&pending, SIGPIPE) == 1) {
    const timespec now{0, 0};
    sigtimedwait(&pipe, nullptr, &now);
  }
  pthread_sigmask(SIG_SETMASK, &old, nullptr);
  errno = saved;
  return written;
}

void syncFolder(const std::string& path) {
  const int dir = ::open(folderOf(path).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir < 0) return;  // the rename itself succeeded; a folder that cannot be opened cannot be synced
  ::fsync(dir);
  ::close(dir);
}

}  // namespace

bool checkWritable(const std::string& path, std::string* error) {
  const auto fail = [&](const std::string& message) {
    if (error) *error = message;
    return false;
  };
  if (path.empty()) return fail("no file name given");
  struct stat st {};
  const bool exists = ::stat(path.c_str(), &st) == 0;
  if (exists) {
    if (const std::string refused = refusedSpecial(path, st.st_mode); !refused.empty()) return fail(refused);
    if (S_ISFIFO(st.st_mode)) {  // opened only to write: a reader is looked for then
      if (::access(path.c_str(), W_OK) != 0) return fail("cannot write \"" + path + "\": " + std::strerror(errno));
      return true;
    }
  }
  const std::string folder = folderOf(path);  // as given
  struct stat fs {};
  if (::stat(folder.c_str(), &fs) != 0) {
    if (errno == ENOENT) return fail("cannot write \"" + path + "\": folder \"" + folder + "\" does not exist");
    return fail("cannot write \"" + path + "\": folder \"" + folder + "\": " + std::strerror(errno));
  }
  if (!S_ISDIR(fs.st_mode)) return fail("cannot write \"" + path + "\": \"" + folder + "\" is not a folder");
  if (const int e = openError(path, exists)) return fail("cannot write \"" + path + "\": " + std::strerror(e));
  if (exists && S_ISCHR(st.st_mode)) return true;  // written in place: no temporary file needed
  if (!folderTakesNewFiles(path)) return fail(noNewFiles(path));
  return true;
}

std::string writeFailure(const std::string& path, const std::string& fallback) {
  struct stat st {};
  const bool exists = ::stat(path.c_str(), &st) == 0;
  if (exists && !S_ISREG(st.st_mode)) {
    const std::string refused = refusedSpecial(path, st.st_mode);
    return refused.empty() ? "cannot write \"" + path + "\": " + fallback : refused;
  }
  if (const int e = openError(path, exists)) return "cannot write \"" + path + "\": " + std::strerror(e);
  if (!folderTakesNewFiles(path)) return noNewFiles(path);
  return "cannot write \"" + path + "\": " + fallback;
}

AtomicFile::AtomicFile(const std::string& path, FileSync sync) : path_(path), target_(path), sync_(sync) {}

AtomicFile::~AtomicFile() { discard(); }

void AtomicFile::discard() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  if (!temporary_.empty()) ::unlink(temporary_.c_str());
  temporary_.clear();
}

bool AtomicFile::fail(std::string* error, int errorNumber) {
  discard();
  if (error) {
    *error = special_ ? "cannot write \"" + path_ + "\": " + std::strerror(errorNumber)
                      : writeFailure(path_, std::strerror(errorNumber));
  }
  return false;
}

bool AtomicFile::refuse(std::string* error, const std::string& why) {
  discard();
  if (error) *error = why;
  return false;
}

// In place, never truncated nor replaced; a FIFO without a reader refused rather than waited for.
bool AtomicFile::openSpecial(unsigned mode, std::string* error) {
  special_ = true;
  fd_ = ::open(path_.c_str(), O_WRONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
  if (fd_ < 0 && errno == ENXIO && S_ISFIFO(mode))
    return refuse(error, "cannot write \"" + path_ + "\": it is a FIFO (named pipe) that nobody reads");
  if (fd_ < 0) return fail(error, errno);
  const int flags = ::fcntl(fd_, F_GETFL);  // from here on a full pipe waits for its reader
  if (flags < 0 || ::fcntl(fd_, F_SETFL, flags & ~O_NONBLOCK) != 0) return fail(error, errno);
  return true;
}

bool AtomicFile::open(std::string* error) {
  struct stat link {};
  if (::lstat(path_.c_str(), &link) == 0 && S_ISLNK(link.st_mode)) {
    char resolved[PATH_MAX];
    if (::realpath(path_.c_str(), resolved)) target_ = resolved;
  }
  struct stat existing {};
  const bool exists = ::stat(target_.c_str(), &existing) == 0;
  if (exists && !S_ISREG(existing.st_mode)) {
    if (const std::string refused = refusedSpecial(path_, existing.st_mode); !refused.empty()) return refuse(error, refused);
    return openSpecial(existing.st_mode, error);
  }
  // A name of our own with O_EXCL rather than mkstemp: the new file's mode then follows the umask.
  static std::atomic<unsigned> counter{0};
  for (int attempt = 0; attempt < 100 && fd_ < 0; ++attempt) {
    const std::string name = target_ + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
    fd_ = ::open(name.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd_ >= 0) temporary_ = name;
    else if (errno != EEXIST) break;
  }
  if (fd_ < 0) return fail(error, errno);
  if (exists && ::fchmod(fd_, existing.st_mode & 07777) != 0) return fail(error, errno);
  return true;
}

bool AtomicFile::write(const char* data, std::size_t size) {
  while (size > 0 && writeErrno_ == 0 && fd_ >= 0) {
    const ssize_t written = special_ ? writeWithoutSigpipe(fd_, data, size) : ::write(fd_, data, size);
    if (written < 0) {
      if (errno != EINTR) writeErrno_ = errno;
      continue;
    }
    data += written;
    size -= static_cast<std::size_t>(written);
  }
  return writeErrno_ == 0 && fd_ >= 0;
}

bool AtomicFile::commit(std::string* error) {
  if (fd_ < 0) return fail(error, EBADF);
  if (writeErrno_ != 0) return fail(error, writeErrno_);
  if (!special_ && sync_ == FileSync::Durable && ::fsync(fd_) != 0) return fail(error, errno);
  const int closed = ::close(fd_);
  fd_ = -1;
  if (closed != 0) return fail(error, errno);
  if (special_) return true;
  if (::rename(temporary_.c_str(), target_.c_str()) != 0) return fail(error, errno);
  temporary_.clear();
  if (sync_ == FileSync::Durable) syncFolder(target_);
  return true;
}

bool writeFileAtomically(const std::string& path, std::string_view text, FileSync sync, std::string* error) {
  AtomicFile file(path, sync);
  if (!file.open(error)) return false;
  file.write(text);
  return file.commit(error);  // also reports a failed write
}

std::string notARegularFile(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0 || S_ISREG(st.st_mode)) return {};
  return "it is " + kindOf(st.st_mode) + ", not a file";
}

int openRegularForReading(const std::string& path, std::string* error) {
  // O_NONBLOCK: opening a FIFO must not wait for a writer before fstat can refuse it.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
  if (fd < 0) {
    if (error) *error = std::strerror(errno);
    return -1;
  }
  struct stat st {};
  std::string problem;
  if (::fstat(fd, &st) != 0) problem = std::strerror(errno);
  else if (!S_ISREG(st.st_mode)) problem = "it is " + kindOf(st.st_mode) + ", not a file";
  const int flags = problem.empty() ? ::fcntl(fd, F_GETFL) : -1;
  if (problem.empty() && (flags < 0 || ::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK) != 0)) problem = std::strerror(errno);
  if (!problem.empty()) {
    ::close(fd);
    if (error) *error = problem;
    return -1;
  }
  return fd;
}

bool readRegularFile(const std::string& path, std::size_t maxBytes, std::string* text, std::string* error) {
  const int fd = openRegularForReading(path, error);
  if (fd < 0) return false;
  text->clear();
  char buffer[1 << 16];
  for (;;) {
    const ssize_t got = ::read(fd, buffer, sizeof buffer);
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) {
      if (error) *error = std::strerror(errno);
      ::close(fd);
      return false;
    }
    if (got == 0) break;
    text->append(buffer, static_cast<std::size_t>(got));
    if (text->size() > maxBytes) break;  // the caller names its own limit
  }
  ::close(fd);
  return true;
}

}  // namespace mpc
