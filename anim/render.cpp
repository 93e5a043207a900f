#include "anim/render.h"

#include <stdexcept>

#include "anim/arm_scene.h"
#include "anim/cobot_scene.h"
#include "anim/video.h"

namespace anim {

AnimationStream stream_animation(const ResolvedAnimation& a, const engine::Log& log) {
  if (a.cobot) return cobot_stream(a, log);
  if (a.arm) return arm_stream(a, log);
  throw std::invalid_argument("animation '" + a.spec.id + "' is neither a cobot nor an arm");
}

Animation build_animation(const ResolvedAnimation& a, const engine::Log& log) {
  return collect(stream_animation(a, log));
}

std::string output_format(const std::filesystem::path& path) {
  const std::string ext = path.extension().string();
  if (ext == ".mp4" || ext == ".gif" || ext == ".html") return ext.substr(1);
  throw std::invalid_argument(path.string() + ": an animation is written as .mp4, .gif or .html, got '" +
                              (ext.empty() ? std::string("no extension") : ext) + "'");
}

void render(const ResolvedAnimation& a, const engine::Log& log, const std::filesystem::path& path,
            const RenderOptions& options) {
  const std::string format = output_format(path);
  AnimationStream scene = stream_animation(a, log);
  if (options.stop && options.stop->load()) throw Interrupted("animation '" + a.spec.id + "' interrupted");
  if (format == "html")
    write_viewer(scene.header, *scene.frames, path, options.viewer, options.stop);
  else
    write_video(scene.header, *scene.frames, path.string(), options.stop);
}

}  // namespace anim
