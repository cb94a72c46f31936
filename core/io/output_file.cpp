#include "core/io/output_file.hpp"

#include <atomic>
#include <cerrno>
#include <climits>
#include <cstdlib>
#include <cstring>

#include <QFileInfo>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace mpc {

namespace {

// errno of opening `path` for writing (0 when it opens); creates and removes it if missing.
int openError(const std::string& path, bool exists) {
  const int fd = exists ? ::open(path.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC)
                        : ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) return errno;
  ::close(fd);
  if (!exists) ::unlink(path.c_str());
  return 0;
}

// Whether a new file can be made beside `path`, as the atomic writers make their temporary
// one. A folder that refuses it only by permission does not count: the writers then write the
// file in place.
bool folderTakesNewFiles(const std::string& path) {
  std::string name = path + ".check-XXXXXX";
  const int fd = ::mkstemp(name.data());
  if (fd < 0) return errno == EACCES;
  ::close(fd);
  ::unlink(name.c_str());
  return true;
}

std::string noNewFiles(const std::string& path, const std::string& folder) {
  return "cannot write \"" + path + "\": folder \"" + folder +
         "\" does not accept new files, and one is needed to replace the file safely";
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
  if (exists && S_ISDIR(st.st_mode)) return fail("cannot write \"" + path + "\": it is a folder");
  const std::string folder = QFileInfo(QString::fromStdString(path)).path().toStdString();  // as given
  struct stat fs {};
  if (::stat(folder.c_str(), &fs) != 0) {
    if (errno == ENOENT) return fail("cannot write \"" + path + "\": folder \"" + folder + "\" does not exist");
    return fail("cannot write \"" + path + "\": folder \"" + folder + "\": " + std::strerror(errno));
  }
  if (!S_ISDIR(fs.st_mode)) return fail("cannot write \"" + path + "\": \"" + folder + "\" is not a folder");
  if (const int e = openError(path, exists)) return fail("cannot write \"" + path + "\": " + std::strerror(e));
  if (!folderTakesNewFiles(path)) return fail(noNewFiles(path, folder));
  return true;
}

std::string writeFailure(const std::string& path, const std::string& fallback) {
  struct stat st {};
  const bool exists = ::stat(path.c_str(), &st) == 0;
  if (exists && S_ISDIR(st.st_mode)) return "cannot write \"" + path + "\": it is a folder";
  if (const int e = openError(path, exists)) return "cannot write \"" + path + "\": " + std::strerror(e);
  if (!folderTakesNewFiles(path)) return noNewFiles(path, QFileInfo(QString::fromStdString(path)).path().toStdString());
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
  if (error) *error = writeFailure(path_, std::strerror(errorNumber));
  return false;
}

bool AtomicFile::open(std::string* error) {
  struct stat link {};
  if (::lstat(path_.c_str(), &link) == 0 && S_ISLNK(link.st_mode)) {
    char resolved[PATH_MAX];
    if (::realpath(path_.c_str(), resolved)) target_ = resolved;
  }
  struct stat existing {};
  const bool exists = ::stat(target_.c_str(), &existing) == 0;
  if (exists && S_ISDIR(existing.st_mode)) return fail(error, EISDIR);
  // A name of our own with O_EXCL rather than mkstemp: the new file's mode then follows the umask.
  static std::atomic<unsigned> counter{0};
  for (int attempt = 0; attempt < 100 && fd_ < 0; ++attempt) {
    const std::string name = target_ + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
    fd_ = ::open(name.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd_ >= 0) temporary_ = name;
    else if (errno != EEXIST) break;
  }
  if (fd_ < 0) {
    if (errno != EACCES || !exists) return fail(error, errno);
    fd_ = ::open(target_.c_str(), O_WRONLY | O_TRUNC | O_CLOEXEC);  // the folder refuses new files
    if (fd_ < 0) return fail(error, errno);
    inPlace_ = true;
    return true;
  }
  if (exists && ::fchmod(fd_, existing.st_mode & 07777) != 0) return fail(error, errno);
  return true;
}

bool AtomicFile::write(const char* data, std::size_t size) {
  while (size > 0 && writeErrno_ == 0 && fd_ >= 0) {
    const ssize_t written = ::write(fd_, data, size);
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
  if (sync_ == FileSync::Durable && ::fdatasync(fd_) != 0) return fail(error, errno);
  const int closed = ::close(fd_);
  fd_ = -1;
  if (closed != 0) return fail(error, errno);
  if (!inPlace_ && ::rename(temporary_.c_str(), target_.c_str()) != 0) return fail(error, errno);
  temporary_.clear();
  return true;
}

}  // namespace mpc
