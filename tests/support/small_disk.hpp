#pragma once
// A 64 KiB tmpfs for the tests of writes under faults (a full disk, a read-only folder): mounted
// in a fresh folder, unmounted and removed at the end. Needs the right to mount (CI runs as
// root); without it `mounted()` is false and `why()` says so, for the test to skip with it.
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

#include <fcntl.h>
#include <sys/mount.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

namespace mpctest {

class SmallDisk {
 public:
  SmallDisk() {
    char name[] = "/tmp/mpc-small-disk-XXXXXX";
    if (!::mkdtemp(name)) {
      why_ = std::string("cannot make a folder for the small disk: ") + std::strerror(errno);
      return;
    }
    root_ = name;
    if (::mount("tmpfs", name, "tmpfs", 0, "size=64k") != 0) {
      why_ = std::string("cannot mount a 64 KiB tmpfs (needs root): ") + std::strerror(errno);
      return;
    }
    mounted_ = true;
  }
  ~SmallDisk() {
    if (mounted_) ::umount2(root_.c_str(), MNT_DETACH);
    if (!root_.empty()) ::rmdir(root_.c_str());
  }
  SmallDisk(const SmallDisk&) = delete;
  SmallDisk& operator=(const SmallDisk&) = delete;

  bool mounted() const { return mounted_; }
  const std::string& why() const { return why_; }
  std::string path(const std::string& name) const { return root_ + "/" + name; }

  // Takes every free block, so that the next write of any size fails with ENOSPC.
  void fill() const {
    const int fd = ::open(path("filler").c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (fd < 0) return;
    const char block[512] = {};
    while (::write(fd, block, sizeof block) > 0) {
    }
    while (::write(fd, block, 1) > 0) {
    }
    ::close(fd);
  }
  // Frees the filler again.
  void empty() const { ::unlink(path("filler").c_str()); }
  // Makes the whole disk read-only (a folder that refuses writes, to root too).
  bool makeReadOnly() const { return ::mount(nullptr, root_.c_str(), nullptr, MS_REMOUNT | MS_RDONLY, nullptr) == 0; }

 private:
  std::string root_, why_;
  bool mounted_ = false;
};

// A private null device (the kernel's 1:3; `full` 1:7, whose writes fail with ENOSPC) at `path`, so
// that a writer that replaced devices would replace this one and not the machine's /dev/null.
// Needs root (mknod); "" on success, else why.
inline std::string makeNullDevice(const std::string& path, bool full = false) {
  ::unlink(path.c_str());
  if (::mknod(path.c_str(), S_IFCHR | 0666, makedev(1, full ? 7 : 3)) != 0)
    return "cannot make a device node (needs root): " + std::string(std::strerror(errno));
  return {};
}

// A fresh FIFO at `path` (an old one removed); "" on success, else why.
inline std::string makeFifo(const std::string& path) {
  ::unlink(path.c_str());
  return ::mkfifo(path.c_str(), 0644) == 0 ? std::string() : "cannot make a FIFO: " + std::string(std::strerror(errno));
}

// The whole file, "" when it cannot be read.
inline std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace mpctest
