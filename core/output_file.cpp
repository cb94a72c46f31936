#include "output_file.hpp"

#include <cerrno>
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

}  // namespace mpc
