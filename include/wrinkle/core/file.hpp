// wrinkle/core/file.hpp — writing output files so that no failure leaves a damaged one.
//
// Every writer of wrinkle (PNG, EXR, OBJ, PLY, JSON) writes to a temporary file in the target's
// folder, closes it, and renames it over the target: a rename within one file system is atomic,
// so the target holds either its previous content or the complete new one — also when the
// process is killed mid-write or the disk fills up. A failed write removes its temporary file; a
// killed one may leave "<path>.tmp-<pid>-<n>" behind (never the target itself).
#pragma once

#include <string>
#include <string_view>

namespace wrinkle {
inline namespace core {

/// Writes `bytes` to `path` as above; throws Error naming the path (cannot create, write failed,
/// cannot replace).
void write_file(const std::string& path, std::string_view bytes);

}  // namespace core
}  // namespace wrinkle
