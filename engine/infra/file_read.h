#pragma once
/// Reading a whole file that came from somewhere the user does not control line by line (a run
/// record, a facts file, a sweep shard's record and manifest, the files a record lists, a
/// plugin): it must be a regular file (not a FIFO, which would block, nor a device such as
/// /dev/zero, which never ends) of at most a given size, checked before it is read, and read
/// with that bound so a file growing meanwhile cannot exceed it.
///
///   const std::string text = engine::read_regular_file(path, engine::kMaxRecordFileBytes,
///                                                      "run record");
///
/// Errors are FileReadError, naming the file, what it is for, and why:
///   'x.json': the run record is a FIFO, not a regular file
///   'x.json': the run record is 1.0 GiB (1073741825 bytes), more than the 64 MiB limit
///   cannot open 'x.json' (the run record): No such file or directory

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

namespace engine {

/// Largest JSON file read whole: a run record, a facts file, a sweep shard's record (64 MiB).
inline constexpr std::uint64_t kMaxRecordFileBytes = 64ull << 20;
/// Largest data file read whole: a file a run record lists (hashed by `rerun`), a sweep
/// shard's manifest (1 GiB).
inline constexpr std::uint64_t kMaxDataFileBytes = 1ull << 30;
/// Largest shared object loaded as a plugin (256 MiB).
inline constexpr std::uint64_t kMaxPluginFileBytes = 256ull << 20;

/// A file that cannot be read, is not a regular file, or is larger than allowed.
class FileReadError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The whole content of `path`, a regular file of at most `max_bytes`; `what` names the file's
/// role in messages ("run record"). Throws FileReadError. A FIFO or device is never read (it
/// is opened non-blocking only to confirm what stat() said).
std::string read_regular_file(const std::string& path, std::uint64_t max_bytes,
                              std::string_view what);

/// The same checks without reading: the size of `path`, a regular file of at most `max_bytes`.
/// Throws FileReadError.
std::uint64_t check_regular_file(const std::string& path, std::uint64_t max_bytes,
                                 std::string_view what);

/// "512 bytes", "3.0 KiB", "64 MiB", "1.0 GiB": a size for messages.
std::string format_bytes(std::uint64_t bytes);

}  // namespace engine
