// libFuzzer target: bytes -> cli::parse_json (the reader of run records, facts files and sweep
// shard records) -> a walk over the tree, as the readers of those files do.
//
// The expected outcome of bad text is a cli::JsonError. Any other exception, a crash (a stack
// overflow from deep nesting, say), a leak, a sanitizer report or a timeout is a finding.
//
// Build and run: scripts/sanitize.sh (docs/testing.md).

#include <cstddef>
#include <cstdint>
#include <string>

#include "cli/json_read.h"

namespace {

constexpr std::size_t kMaxInput = 1 << 17;  // bytes of JSON (regressions: 100000 deep)

// Every node once, as find_key() in the report does (recursively: the depth is bounded).
std::size_t walk(const cli::Json& j) {
  std::size_t n = 1 + j.string.size();
  for (const auto& e : j.array) n += walk(e);
  for (const auto& m : j.object) n += m.first.size() + walk(m.second);
  if (j.kind == cli::Json::Kind::kObject) (void)j.get("points");
  return n;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > kMaxInput) return -1;  // not added to the corpus
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)walk(cli::parse_json(text));
  } catch (const cli::JsonError&) {
  }
  return 0;
}
