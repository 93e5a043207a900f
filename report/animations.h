#pragma once
// The animations of the conformance report (`blocksim report`): after the runs, every
// <animation> an experiment declares (anim/animation_spec.h) is drawn from the run's CSV as the
// interactive viewer (anim/html.h) DIR/animations/<run>/<id>.html; the page shows it in the
// experiment's section beside its figures. The viewers load one shared copy of three.js,
// DIR/animations/three.min.js (and OrbitControls.js).
//
// An animation that cannot be drawn (a column the CSV lacks, a run without rows, three.js not
// installed) is a warning, not a failed report: the page and stderr say why.

#include <filesystem>
#include <string>
#include <vector>

#include "engine/running/row_writer.h"

namespace report {

/// One declared animation of a run and how it came out.
struct RunAnimation {
  std::string id;       ///< the <animation>'s id ("" when the declarations could not be read)
  std::string rel;      ///< animations/<run>/<id>.html, relative to the report folder; "" if not drawn
  std::string warning;  ///< why it was not drawn ("" when drawn)
  std::size_t frames = 0;
};

/// The folder of the viewers below the report folder.
inline constexpr const char* kAnimationsDir = "animations";

/// Copy three.js once into out/animations, where the viewers load it from. Returns "" or why
/// not (then the viewers cannot play: a warning).
std::string prepare_animations(const std::filesystem::path& out);

/// Draw every animation that `experiment` (a diagram file; `include_paths` as the run's) declares
/// from its run's rows `log` (nullptr: the run left none) into out/animations/<run>/<id>.html.
/// Never throws: a problem is the `warning` of its entry (of the only entry, id "", when the
/// declarations of a run with rows cannot be read; without rows, none: the run's own error
/// says why).
std::vector<RunAnimation> render_animations(const std::string& experiment, const std::string& run,
                                            const engine::Log* log,
                                            const std::vector<std::string>& include_paths,
                                            const std::filesystem::path& out);

}  // namespace report
