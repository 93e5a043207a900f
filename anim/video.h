#pragma once
// An animation (anim/scene.h) as a video file, through ffmpeg.
//
// Every frame (of Animation::frames, or made one at a time by a FrameSource) becomes one video
// frame, in order, shown for 1 / fps seconds (so a video of N frames lasts N / fps seconds);
// the frames are drawn by anim/raster.h at Animation::width x height and piped to an ffmpeg
// child process as raw BGRA pixels on its standard input, one frame at a time (one frame and
// one image in memory, reused; the static lines drawn once). The format comes from the file
// name:
//   .mp4  H.264 (libx264, yuv420p, +faststart for browsers). yuv420p needs an even width and
//         height: an odd side gets one background-coloured pixel column or row more.
//   .gif  a 256-colour palette made from all frames (ffmpeg's palettegen, a first pass), then
//         the frames mapped onto it (paletteuse, a second pass: the frames are drawn twice);
//         the GIF loops.
// The file is written to a temporary name beside it and renamed only when ffmpeg succeeded: a
// failure leaves no file behind, and an older file of that name as it was.
//
// ffmpeg is found on PATH, or taken from the environment variable BLOCKSIM_FFMPEG when set
// (Debian package: ffmpeg).

#include <atomic>
#include <string>

#include "anim/scene.h"

namespace anim {

/// Write `a` to `path` (see the top of this file). Throws std::runtime_error, naming the path:
/// a file name that ends neither in .mp4 nor .gif, no frames, an fps that is not a positive
/// number, an image size outside 1x1 .. 16384x16384, ffmpeg missing ("ffmpeg not found:
/// install ffmpeg (Debian)") or failing (its exit status and messages).
void write_video(const Animation& a, const std::string& path);

/// The same with the frames of `frames` (made one at a time; Animation::frames is not read).
/// When `stop` becomes true (checked before each frame), ffmpeg is stopped, no file is left
/// (an older file at `path` stays as it was) and anim::Interrupted is thrown.
void write_video(const Animation& a, FrameSource& frames, const std::string& path,
                 const std::atomic<bool>* stop = nullptr);

/// The ffmpeg program write_video() runs: $BLOCKSIM_FFMPEG when set and not empty, else
/// "ffmpeg" (looked up on PATH).
std::string ffmpeg_program();

}  // namespace anim
