// libFuzzer target: bytes -> engine::Metric::parse (the metric language of `sweep --metric`,
// facts files and blocksim.Metric) -> columns() -> evaluate() over a small fixed log.
//
// The expected outcome of bad text is an engine::MetricError (at parse or evaluation: an
// unknown column, at() outside the log, ...). Any other exception, a crash (a stack overflow
// from deep nesting, say), a leak, a sanitizer report or a timeout is a finding.
//
// Build and run: scripts/sanitize.sh (docs/testing.md).

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "engine/output/metrics.h"

namespace {

constexpr std::size_t kMaxInput = 1 << 17;  // bytes of metric text (regressions: 100000 deep)

const engine::Log& fuzz_log() {
  static const engine::Log* l = [] {
    auto* g = new engine::Log;
    g->columns = {"t", "x", "y", "R[1][2]", "e"};
    for (int k = 0; k <= 4; ++k) {
      const double t = 0.25 * k;
      for (double v : {t, t * t, 1.0 - 2.0 * t, 3.0, 0.5 / (1.0 + k)}) g->data.push_back(v);
    }
    return g;
  }();
  return *l;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > kMaxInput) return -1;  // not added to the corpus
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const engine::Metric m = engine::Metric::parse(text);
    (void)m.columns();
    (void)m.evaluate(fuzz_log());
  } catch (const engine::MetricError&) {
  }
  return 0;
}
