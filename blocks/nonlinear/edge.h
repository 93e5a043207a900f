#pragma once
/// Edge detection at major steps, shared by HitCrossing and the Integrator's external reset.
///
/// Simulink's trigger rule: rising means from negative to zero or positive, or from zero to
/// positive; falling is the mirror image. Only the side of zero (−1, 0, +1) of the signal at
/// the previous major step is kept in memory (kSideUnknown before the first one, where no edge
/// is reported). A crossing located by the solver (zero_crossing_fired ≠ 0) decides the new
/// side even when the value at the root is a rounding error short of zero, so one crossing
/// gives exactly one edge.

#include <string>

#include "engine/infra/errors.h"

namespace blocks {

enum class EdgeDirection { kRising, kFalling, kEither };

/// Memory value before the first major step.
inline constexpr double kSideUnknown = 2.0;

/// "rising", "falling" or "either"; anything else throws ParameterError(param).
inline EdgeDirection parse_edge(const std::string& param, const std::string& text) {
  if (text == "rising")
    return EdgeDirection::kRising;
  if (text == "falling")
    return EdgeDirection::kFalling;
  if (text == "either")
    return EdgeDirection::kEither;
  throw engine::ParameterError(param,
                               "expected 'rising', 'falling' or 'either', got '" + text + "'");
}

/// Side of zero of `v` at a major step; a located crossing (`fired` = ±1) decides.
inline int side_of_zero(double v, int fired) {
  if (fired != 0)
    return fired > 0 ? 1 : -1;
  return (v > 0.0) - (v < 0.0);
}

/// Edge from the previous side (memory) to the current one: +1 rising, −1 falling, 0 none.
inline int edge_between(double previous, int now) {
  if (previous == kSideUnknown)
    return 0;
  const int p = static_cast<int>(previous);
  if ((p < 0 && now >= 0) || (p == 0 && now > 0))
    return 1;
  if ((p > 0 && now <= 0) || (p == 0 && now < 0))
    return -1;
  return 0;
}

inline bool edge_matches(EdgeDirection d, int edge) {
  switch (d) {
    case EdgeDirection::kRising:
      return edge > 0;
    case EdgeDirection::kFalling:
      return edge < 0;
    case EdgeDirection::kEither:
      return edge != 0;
  }
  return false;
}

}  // namespace blocks
