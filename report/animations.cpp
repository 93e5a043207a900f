#include "report/animations.h"

#include <exception>

#include "anim/animation_spec.h"
#include "anim/render.h"
#include "blocksim/blocksim.h"

namespace report {

namespace fs = std::filesystem;

namespace {

anim::ViewerOptions shared_viewer() {
  anim::ViewerOptions v;
  v.three_url = "../";  // animations/<run>/<id>.html loads animations/three.min.js
  return v;
}

}  // namespace

std::string prepare_animations(const fs::path& out) {
  try {
    fs::create_directories(out / kAnimationsDir);
    anim::copy_three(out / kAnimationsDir, shared_viewer());
    return "";
  } catch (const std::exception& e) {
    return e.what();
  }
}

std::vector<RunAnimation> render_animations(const std::string& experiment, const std::string& run,
                                            const engine::Log* log,
                                            const std::vector<std::string>& include_paths,
                                            const fs::path& out) {
  std::vector<RunAnimation> result;
  std::shared_ptr<const engine::Diagram> d;
  std::vector<anim::AnimationSpec> specs;
  try {
    blocksim::Options o;
    o.include_paths = include_paths;
    d = blocksim::Model::read(experiment, o);
    specs = anim::parse_animations(*d);
  } catch (const std::exception& e) {
    // A run without rows failed on its own (a diagram that does not load): its error says it.
    if (log && log->rows() > 0)
      result.push_back({"", "", std::string("animations not read: ") + e.what(), 0});
    return result;
  }
  for (const auto& spec : specs) {
    RunAnimation a;
    a.id = spec.id;
    try {
      if (!log || log->rows() == 0 || !log->kept())
        throw std::runtime_error("the run left no rows");
      const anim::ResolvedAnimation resolved = anim::resolve(spec, log->columns, d.get());
      const std::string rel = std::string(kAnimationsDir) + "/" + run + "/" + spec.id + ".html";
      fs::create_directories(out / kAnimationsDir / run);
      anim::RenderOptions ro;
      ro.viewer = shared_viewer();
      anim::render(resolved, *log, out / rel, ro);
      a.frames = anim::frame_times(log->at(0, 0), log->at(log->rows() - 1, 0), spec.fps, spec.speed).size();
      a.rel = rel;
    } catch (const std::exception& e) {
      a.warning = e.what();
    }
    result.push_back(std::move(a));
  }
  return result;
}

}  // namespace report
