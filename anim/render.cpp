#include "anim/render.h"

#include <stdexcept>

#include "anim/arm_scene.h"
#include "anim/cobot_scene.h"
#include "anim/video.h"

namespace anim {

Animation build_animation(const ResolvedAnimation& a, const engine::Log& log) {
  if (a.cobot) return cobot_animation(a, log);
  if (a.arm) return arm_animation(a, log);
  throw std::invalid_argument("animation '" + a.spec.id + "' is neither a cobot nor an arm");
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
  const Animation scene = build_animation(a, log);
  if (options.stop && options.stop->load()) throw Interrupted("animation '" + a.spec.id + "' interrupted");
  if (format == "html")
    write_viewer(scene, path, options.viewer);
  else
    write_video(scene, path.string());
}

}  // namespace anim
