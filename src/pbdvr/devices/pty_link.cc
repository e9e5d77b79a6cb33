#include "pbdvr/devices/pty_link.h"

#include <fcntl.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "pbdvr/core/error.h"

namespace pbdvr::devices {

PtyLink::PtyLink(std::string link_path) : link_path_(std::move(link_path)) {
  master_fd_ = ::posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (master_fd_ < 0) Fail("cannot create a pseudo-terminal: {}", std::strerror(errno));
  if (::grantpt(master_fd_) != 0 || ::unlockpt(master_fd_) != 0) {
    ::close(master_fd_);
    Fail("cannot unlock a pseudo-terminal: {}", std::strerror(errno));
  }
  char name[128] = {};
  if (::ptsname_r(master_fd_, name, sizeof name) != 0) {
    ::close(master_fd_);
    Fail("cannot name a pseudo-terminal: {}", std::strerror(errno));
  }
  slave_path_ = name;
  ::fcntl(master_fd_, F_SETFL, ::fcntl(master_fd_, F_GETFL) | O_NONBLOCK);
  slave_keep_fd_ = ::open(name, O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (slave_keep_fd_ >= 0) {
    termios tio{};
    ::tcgetattr(slave_keep_fd_, &tio);
    ::cfmakeraw(&tio);
    ::tcsetattr(slave_keep_fd_, TCSANOW, &tio);
  }
  if (!link_path_.empty()) {
    struct stat st {};
    if (::lstat(link_path_.c_str(), &st) == 0) {
      if (!S_ISLNK(st.st_mode)) {
        ::close(master_fd_);
        if (slave_keep_fd_ >= 0) ::close(slave_keep_fd_);
        Fail("{}: exists and is not a symlink; refusing to replace it", link_path_);
      }
      ::unlink(link_path_.c_str());
    }
    if (::symlink(name, link_path_.c_str()) != 0) {
      const int err = errno;
      ::close(master_fd_);
      if (slave_keep_fd_ >= 0) ::close(slave_keep_fd_);
      Fail("{}: cannot create symlink to {}: {}", link_path_, name, std::strerror(err));
    }
  }
}

PtyLink::~PtyLink() { Unplug(); }

void PtyLink::Unplug() {
  RemoveLink();  // first, so that the link never names a closed pty
  if (slave_keep_fd_ >= 0) ::close(slave_keep_fd_);
  slave_keep_fd_ = -1;
  if (master_fd_ >= 0) ::close(master_fd_);
  master_fd_ = -1;
}

// An unplugged USB serial adapter takes its device node with it. Leaving the symlink would
// also be wrong in a worse way: once the pty is closed the kernel reuses its number, and a
// driver reopening the stale link would talk to whichever emulator got /dev/pts/N next.
void PtyLink::RemoveLink() {
  if (link_path_.empty()) return;
  char target[256] = {};
  const ssize_t n = ::readlink(link_path_.c_str(), target, sizeof target - 1);
  if (n > 0 && slave_path_ == std::string(target, static_cast<size_t>(n))) {
    ::unlink(link_path_.c_str());
  }
}

}  // namespace pbdvr::devices
