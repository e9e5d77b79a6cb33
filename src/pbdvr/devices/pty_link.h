#pragma once
// A pseudo-terminal standing in for a serial device: the emulator owns the master side, the
// slave (/dev/pts/N) is symlinked at a path of the user's choice so that drivers open it like
// /dev/ttyUSB0.

#include <string>

namespace pbdvr::devices {

class PtyLink {
 public:
  // Creates the pty (slave in raw mode) and the symlink `link_path` (empty: no symlink). An
  // existing symlink at link_path is replaced; any other existing file is an error.
  explicit PtyLink(std::string link_path);
  ~PtyLink();  // closes both sides and removes the symlink
  PtyLink(const PtyLink&) = delete;
  PtyLink& operator=(const PtyLink&) = delete;

  int master_fd() const { return master_fd_; }
  const std::string& slave_path() const { return slave_path_; }
  const std::string& link_path() const { return link_path_; }
  // The port the driver should open: the link when there is one, else the slave.
  const std::string& port() const { return link_path_.empty() ? slave_path_ : link_path_; }
  // "Unplugs" the device for good: removes the symlink and closes the master, so that the
  // driver sees a hang-up and a reopen finds no device.
  void Unplug();
  bool unplugged() const { return master_fd_ < 0; }

 private:
  void RemoveLink();  // only if it still names our slave

  std::string link_path_, slave_path_;
  int master_fd_ = -1;
  int slave_keep_fd_ = -1;  // held open so that the master never sees a hang-up on reopen
};

}  // namespace pbdvr::devices
