// SPDX-License-Identifier: GPL-2.0-or-later
//
// Room for the next write. A run that would fill the file system (or pass
// the process's file-size limit, `ulimit -f`) stops *before* the write
// that would not fit, so the output keeps its last complete frame and
// status, and the checkpoint its last complete state: a write that fails
// half-way can leave an HDF5 file that no longer opens. require_space()
// asks for the bytes of the write plus a reserve (the status attribute
// written after the refusal, the HDF5 metadata) and throws NoSpace, whose
// message names the path, what the write needs and what is left.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

namespace collapse {

class NoSpace : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Kept free after every write: 1 MiB.
constexpr std::uint64_t kSpaceReserve = 1u << 20;

// The bytes a write of `bytes` more to `path` (an existing file or one to
// be made) may still take: the smaller of the space left on its file system
// for this user (statvfs f_bavail) and, for a file-size limit, the limit
// less the file's current size. `why` (optional) says which one binds.
std::uint64_t space_for(const std::string& path, std::string* why = nullptr);

// Throws NoSpace unless `bytes` + kSpaceReserve fit (space_for).
void require_space(const std::string& path, std::uint64_t bytes);

// What to tell the user after a refusal: "OUTPUT keeps its last complete
// frame: free space and ..." -- resume with `resume_flag` when a
// checkpoint exists, else run again.
std::string no_space_advice(const std::string& output, bool have_checkpoint, const std::string& resume_flag);

// A write past the file-size limit then fails with EFBIG instead of
// killing the process silently (SIGXFSZ): the run can say so.
void ignore_file_size_signal();

}  // namespace collapse
