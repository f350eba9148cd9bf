// Reading an input file whole (scenario, vehicle and actuation files, logs for `identify`): only
// regular files, up to a size limit, so that a device (/dev/zero), a FIFO or a huge file is refused
// at once instead of blocking or filling memory.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>

namespace uvtrack {

/// Default limit of ReadTextFile: 64 MiB (the largest shipped input is a few kB; a logged 24 h run
/// read back by `identify` is the big case, and it is read from a CSV of that order).
inline constexpr std::size_t kMaxInputFileBytes = std::size_t{64} << 20;

/// The file's bytes. Throws uvtrack::Error naming the path (and `what`, e.g. "scenario file")
/// when it cannot be opened, is not a regular file (a folder, device, FIFO or socket), is larger
/// than max_bytes, or a read fails.
std::string ReadTextFile(const std::filesystem::path& path, const std::string& what,
                         std::size_t max_bytes = kMaxInputFileBytes);

}  // namespace uvtrack
