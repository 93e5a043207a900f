#pragma once
/// SHA-256 (FIPS 180-4) of a byte string, as 64 lower-case hex digits. Used for the run record:
/// every file a diagram load reads is listed with its digest, and `blocksim rerun` compares them.

#include <string>
#include <string_view>

namespace engine {

std::string sha256_hex(std::string_view data);

}  // namespace engine
