// libFuzzer target: XML text -> load_diagram_text -> compile -> resolve_settings -> a bounded run
// (and the text outputs of a run: describe, DOT, CSV, JSON).
//
// Expected outcomes are a DiagramError (load, compile, settings) or a SimulationError (the
// run, which returns it in its result rather than throwing). Any other exception, a crash, a
// leak, a sanitizer report or a libFuzzer timeout/OOM is a finding.
//
// The run is bounded here so that the fuzzer measures crashes, not slowness: t_end is capped
// at kMaxTEnd, the logged rows at kMaxRows, fixed steps at kMaxSteps per run, and each run
// stops (a watchdog thread sets the engine's stop flag, checked at every major step) after
// kWallBudget of wall time.
//
// Relative subsystem files resolve against the directory of BLOCKSIM_FUZZ_ANCHOR (a file
// path; default: diagrams/cobot/fuzz-input.xml of the source tree), so the seeds taken from
// diagrams/cobot/ load their figure subsystems.
//
// Build and run: scripts/sanitize.sh (docs/testing.md).

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <stop_token>
#include <thread>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <string>

#include "blocks/register_all.h"
#include "engine/compiling/compile.h"
#include "engine/infra/errors.h"
#include "engine/output/output.h"
#include "engine/running/simulation.h"
#include "engine/loading/extra_tags.h"
#include "engine/loading/xml_loader.h"

namespace {

constexpr double kMaxTEnd = 1.0;            // s of simulated time
constexpr double kMaxRows = 200.0;          // logged rows
constexpr double kMaxSteps = 20000.0;       // fixed steps (rk4, euler)
constexpr std::size_t kMaxInput = 1 << 16;  // bytes of XML
constexpr auto kWallBudget = std::chrono::milliseconds(250);

const engine::Registry& registry() {
  static const engine::Registry* reg = [] {
    auto* r = new engine::Registry;
    blocks::register_all(*r);
    return r;
  }();
  return *reg;
}

const std::string& anchor() {
  static const std::string a = [] {
    const char* e = std::getenv("BLOCKSIM_FUZZ_ANCHOR");
    return std::string(e && *e ? e : BLOCKSIM_SOURCE_DIR "/diagrams/cobot/fuzz-input.xml");
  }();
  return a;
}

/// Settings a subsystem file does not give, so that it runs too (only where missing).
engine::SimSettings fallback(const engine::SimSettings& d) {
  engine::SimSettings o;
  if (!d.t_end) o.t_end = 1.0;
  if (!d.output_step) o.output_step = 0.1;
  if (!d.solver) {
    o.solver = "rk4";
    if (!d.step) o.step = 0.01;
  }
  return o;
}

void bound(engine::RunSettings& s) {
  if (s.t_end > kMaxTEnd) s.t_end = kMaxTEnd;
  if (s.t_end / s.output_step > kMaxRows) s.output_step = s.t_end / kMaxRows;
  if (s.solver.fixed_step > 0.0 && s.t_end / s.solver.fixed_step > kMaxSteps)
    s.solver.fixed_step = s.t_end / kMaxSteps;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > kMaxInput) return -1;  // not added to the corpus
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    engine::LoadOptions lo;
    lo.extra_tags = engine::kDiagramExtraTags;  // as the CLI does
    std::shared_ptr<engine::Diagram> d(engine::load_diagram_text(text, anchor(), registry(), lo));
    const auto cd = engine::compile(d);
    (void)cd->describe();
    (void)cd->to_dot();
    engine::RunSettings s = engine::resolve_settings(d->settings, fallback(d->settings), anchor());
    bound(s);
    engine::Simulation sim(cd, s);
    std::atomic<bool> stop{false};
    sim.set_stop_flag(&stop);
    engine::RunResult r;
    {
      std::mutex m;
      std::condition_variable_any cv;
      std::jthread watchdog([&](std::stop_token st) {
        std::unique_lock lock(m);
        if (!cv.wait_for(lock, st, kWallBudget, [] { return false; })) stop.store(true);
      });
      r = sim.run();
    }  // the jthread's destructor requests stop, which wakes the watchdog at once
    (void)engine::csv_text(r.log);
    (void)engine::metadata_json(*cd, r);
  } catch (const engine::DiagramError&) {
  } catch (const engine::SimulationError&) {
  }
  return 0;
}
