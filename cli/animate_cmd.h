#pragma once
// `blocksim animate RUN.csv --kind cobot|arm [--from EXPERIMENT.xml] [--id ID] -o FILE`: the
// robot of a run written earlier, as a video (.mp4, .gif) or the interactive page (.html),
// through anim::render like `blocksim run --animations`.
//
// The animation drawn: with --from, the <animation> of --kind the diagram declares (--id picks
// one of several; the defaults of anim/animation_spec.h when it declares none), and for an arm
// the DH table of its DhChain; without --from, the defaults of a cobot animation (an arm needs
// --from). --fps, --speed, --trail, --size and every --column NAME=VALUE replace that
// animation's attributes.

#include <atomic>

#include "cli/options.h"

namespace cli {

/// Returns 0, or 130 when `stop` was set before or during the render (no file is left).
/// Throws UsageError for options that do not fit together (the exit status 2 of main), and
/// engine::DiagramError or std::runtime_error for a CSV or diagram that cannot be drawn (1).
int cmd_animate(const Options& o, const std::atomic<bool>& stop);

}  // namespace cli
