#pragma once
// One animation of a run to one file: the entry point `blocksim run --animations`, `blocksim
// animate`, the Python module and the report share. The format comes from the file name:
//   .mp4, .gif   a video (anim/video.h), frames drawn with Cairo (anim/raster.h)
//   .html        the interactive three.js viewer (anim/html.h), three.js copied beside it
//
//   const auto resolved = anim::resolve(spec, log.columns, &diagram);
//   anim::render(resolved, log, "out/anim_5_3.mp4");
#include <atomic>
#include <filesystem>
#include <string>

#include "anim/animation_spec.h"
#include "anim/html.h"
#include "anim/scene.h"
#include "engine/running/row_writer.h"

namespace anim {

struct RenderOptions {
  /// Checked between frames; when it becomes true the render stops, leaves no file behind and
  /// throws anim::Interrupted (a SIGINT handler sets it). nullptr: never stops.
  const std::atomic<bool>* stop = nullptr;
  ViewerOptions viewer;  ///< where three.js is installed (.html)
};

// anim::Interrupted (anim/scene.h) is thrown by render() when RenderOptions::stop was set.

/// The scene of a resolved animation over the rows of `log` (kept in memory), its frames made
/// when asked: cobot_stream or arm_stream by its kind. The stream reads `log`, which must
/// outlive it. Throws std::invalid_argument (see render()).
AnimationStream stream_animation(const ResolvedAnimation& a, const engine::Log& log);

/// The scene of a resolved animation over the rows of `log` (kept in memory) with every frame
/// made: cobot_animation or arm_animation by its kind.
Animation build_animation(const ResolvedAnimation& a, const engine::Log& log);

/// The formats render() writes, from the file name's extension: "mp4", "gif", "html"; throws
/// std::invalid_argument naming the file and the three extensions otherwise.
std::string output_format(const std::filesystem::path& path);

/// Write the animation `a` of the run `log` to `path` (format from the extension), one frame at
/// a time (the memory of a video does not grow with its length). Throws std::invalid_argument
/// (bad extension, an animation the log cannot draw, more than kMaxFrames frames, a page over
/// ViewerOptions::max_bytes: both naming the speed that fits), std::runtime_error
/// (ffmpeg or three.js missing, a file that cannot be written), anim::Interrupted; in every
/// case no file is left at `path` other than an older one as it was.
void render(const ResolvedAnimation& a, const engine::Log& log, const std::filesystem::path& path,
            const RenderOptions& options = {});

}  // namespace anim
