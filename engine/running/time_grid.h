#pragma once
/// The time grid of a run: sample hits and output times as integer multiples of one base tick
/// (an exact rational), so equal times compare equal and no hit is lost to floating-point drift.

#include <string>
#include <vector>

#include "engine/compiling/compile.h"
#include "engine/infra/errors.h"
#include "engine/running/settings.h"

namespace engine {

/// Base tick of the sample-time grid: an exact rational num/den seconds.
struct Tick {
  long long num = 1, den = 1;
  /// Time of tick k as one correctly rounded division (identical for identical k). The run
  /// checks before it starts that k * num fits in 64 bits for every tick it will count
  /// (plan_time_grid); a k beyond that is a broken invariant, not a wrapped product.
  double time(long long k) const {
    long long kn = 0;
    ENGINE_DEMAND(!__builtin_mul_overflow(k, num, &kn));
    return static_cast<double>(kn) / static_cast<double>(den);
  }
};

/// Greatest common tick of the given positive durations (each approximated as a rational
/// with denominator <= 1e9, relative error <= 1e-12). Throws DiagramError if they are not
/// commensurate enough to count in 64-bit ticks. Every product is overflow-checked.
Tick common_tick(const std::vector<double>& durations, const std::string& where);

/// The integer time grid of a run: the base tick, the output step and every discrete rate in
/// ticks, the last output row. Built before anything runs.
struct TimeGrid {
  Tick tick;
  long long out_ticks = 0;    ///< output_step in ticks
  long long out_k_max = 0;    ///< index of the last output row (rows = out_k_max + 1)
  long long end_ticks = 0;    ///< ticks up to t_end (rounded up)
  std::vector<long long> rate_period, rate_offset;  ///< per rate of the diagram, in ticks
  long long rows() const { return out_k_max + 1; }
};

/// Time grid of `cd` run with `s`. Throws DiagramError (located at the settings) when the grid
/// cannot be represented: durations not commensurate, a common tick too fine, or t_end so far
/// away that its tick count overflows 64 bits (the message gives the largest t_end that fits).
TimeGrid plan_time_grid(const CompiledDiagram& cd, const RunSettings& s);

}  // namespace engine
