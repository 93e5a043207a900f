#pragma once
// `blocksim bode FILE (--input ADDR... --output ADDR... | --loop ADDR) [--at T] [--w A:B:N]
// --out DIR`: the frequency response of the diagram linearized around an operating point
// (engine/analysis/linearize.h, engine/infra/lti.h), as DIR/<run name>.bode.csv and a figure
// DIR/<run name>.bode.png (.svg, .gp). With --loop ADDR: the loop transfer function opened at
// that signal, its gain and phase margins and the closed-loop poles, printed and written to
// DIR/<run name>.margins.json.
//
// `blocksim poles FILE [--at T] [--out DIR]`: the eigenvalues of A with their damping ratio and
// natural frequency, printed (and written to DIR/<run name>.poles.json with --out).
//
// Exit status: 0 written, 1 diagram error (an address that is not a signal, a --loop at a vector
// signal, T outside the run, a figure gnuplot could not draw), 2 usage.

#include "cli/options.h"

namespace cli {

int cmd_bode(const Options& o);
int cmd_poles(const Options& o);

}  // namespace cli
