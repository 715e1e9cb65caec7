// SPDX-License-Identifier: GPL-2.0-or-later
#include "common/output_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>

namespace collapse {

namespace {

std::string read_all(int fd) {
  std::string s;
  char buf[256];
  if (lseek(fd, 0, SEEK_SET) < 0) return s;
  ssize_t n;
  while ((n = read(fd, buf, sizeof buf)) > 0) s.append(buf, static_cast<size_t>(n));
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

std::string host_name() {
  char h[256] = {0};
  if (gethostname(h, sizeof h - 1) != 0) return "unknown-host";
  return h;
}

std::string utc_now() {
  char b[32];
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  std::strftime(b, sizeof b, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return b;
}

}  // namespace

OutputLock::OutputLock(const std::string& output) : path_(output + ".lock") {
  // The lock file is removed on release; a process that opened it before
  // the removal may then hold a lock on a file no longer in the folder, so
  // the lock counts only once the path still names the locked file.
  for (;;) {
    fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw std::runtime_error(path_ + ": cannot create the output's lock: " + std::strerror(errno));
    if (flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      const int e = errno;
      const std::string holder = read_all(fd_);
      ::close(fd_);
      fd_ = -1;
      if (e == EWOULDBLOCK)
        throw OutputLocked(output + " is being written by another process (" +
                           (holder.empty() ? std::string("holder unknown") : "host pid since: " + holder) +
                           "; lock " + path_ + ")");
      throw std::runtime_error(path_ + ": cannot lock: " + std::strerror(e));
    }
    struct stat held{}, named{};
    if (fstat(fd_, &held) == 0 && stat(path_.c_str(), &named) == 0 && held.st_ino == named.st_ino &&
        held.st_dev == named.st_dev)
      break;
    ::close(fd_);  // removed by its holder meanwhile: take the new one
    fd_ = -1;
  }
  // A line left in a lock nobody holds: its writer ended without releasing
  // (killed, or its machine stopped).
  taken_over_ = read_all(fd_);
  const std::string line = host_name() + " " + std::to_string(getpid()) + " " + utc_now() + "\n";
  if (ftruncate(fd_, 0) != 0 || pwrite(fd_, line.data(), line.size(), 0) != static_cast<ssize_t>(line.size())) {
    const int e = errno;
    ::unlink(path_.c_str());   // held by us: no empty lock file is left behind (full disk)
    ::close(fd_);
    fd_ = -1;
    throw std::runtime_error(path_ + ": cannot write the output's lock: " + std::strerror(e));
  }
}

OutputLock::~OutputLock() {
  if (fd_ < 0) return;
  ::unlink(path_.c_str());  // released: removed while still held (see the constructor)
  ::close(fd_);
}

}  // namespace collapse
