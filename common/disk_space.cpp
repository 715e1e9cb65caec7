// SPDX-License-Identifier: GPL-2.0-or-later
#include "disk_space.hpp"

#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/statvfs.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <sstream>

namespace collapse {

namespace {
std::string folder_of(const std::string& path) {
  const auto s = path.find_last_of('/');
  if (s == std::string::npos) return ".";
  return s == 0 ? "/" : path.substr(0, s);
}
std::string mib(std::uint64_t b) {
  std::ostringstream o;
  o.precision(3);
  o << static_cast<double>(b) / (1024.0 * 1024.0) << " MiB";
  return o.str();
}
}  // namespace

std::uint64_t space_for(const std::string& path, std::string* why) {
  std::uint64_t room = UINT64_MAX;
  struct statvfs fs {};
  if (statvfs(folder_of(path).c_str(), &fs) == 0) {
    room = static_cast<std::uint64_t>(fs.f_bavail) * fs.f_frsize;
    if (why) *why = "free on the file system of " + folder_of(path);
  }
  struct rlimit lim {};
  if (getrlimit(RLIMIT_FSIZE, &lim) == 0 && lim.rlim_cur != RLIM_INFINITY) {
    struct stat st {};
    const std::uint64_t size = stat(path.c_str(), &st) == 0 ? static_cast<std::uint64_t>(st.st_size) : 0;
    const std::uint64_t left = lim.rlim_cur > size ? lim.rlim_cur - size : 0;
    if (left < room) {
      room = left;
      if (why) *why = "left under the file-size limit (ulimit -f " + std::to_string(lim.rlim_cur / 1024) + ")";
    }
  }
  return room;
}

void require_space(const std::string& path, std::uint64_t bytes) {
  std::string why;
  const std::uint64_t room = space_for(path, &why);
  if (room >= bytes + kSpaceReserve) return;
  throw NoSpace(path + ": no space for the next write (it needs about " + mib(bytes + kSpaceReserve) +
                ", " + mib(room) + " " + why + ")");
}

std::string no_space_advice(const std::string& output, bool have_checkpoint, const std::string& resume_flag) {
  return output + " keeps its last complete frame: free space and " +
         (have_checkpoint ? "run the same command with " + resume_flag + " to continue from the last checkpoint"
                          : std::string("run the same command again (there is no checkpoint yet: the run starts over)"));
}

void ignore_file_size_signal() { std::signal(SIGXFSZ, SIG_IGN); }

}  // namespace collapse
