#pragma once
/// SHA-256 (FIPS 180-4) of a byte string, as 64 lower-case hex digits. Used for the run record:
/// every file a diagram load reads is listed with its digest, and `blocksim rerun` compares them.

#include <string>
#include <string_view>

namespace engine {

///
/// The 64-byte blocks are compressed with the CPU's SHA extensions (SHA-NI: x86-64 with the
/// `sha` and `sse4.1` features, checked at run time) when it has them, else by the portable
/// code; both give the same digest (tests/engine/parameters_test.cpp compares them).
std::string sha256_hex(std::string_view data);

/// The portable code alone.
std::string sha256_hex_portable(std::string_view data);
/// The SHA-NI code when the CPU has it (else the portable code).
std::string sha256_hex_sha_ni(std::string_view data);
/// Whether this CPU (and build) can use the SHA-NI code.
bool sha256_has_sha_ni();

}  // namespace engine
