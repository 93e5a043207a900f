// Frames kept or made when asked (anim/scene.h).
#include "anim/scene.h"

namespace anim {

Animation collect(AnimationStream s) {
  Animation a = std::move(s.header);
  a.frames.clear();
  if (!s.frames) return a;
  a.frames.resize(s.frames->size());
  for (std::size_t k = 0; k < a.frames.size(); ++k) s.frames->frame(k, a.frames[k]);
  return a;
}

Frame flattened(const Animation& a, const Frame& f) {
  Frame out;
  out.t = f.t;
  out.lines = a.static_lines;
  for (const PathReveal& r : f.reveals) {
    const Polyline& p = a.paths.at(r.path);
    Polyline l = p;
    l.points.assign(p.points.begin() + static_cast<std::ptrdiff_t>(r.first),
                    p.points.begin() + static_cast<std::ptrdiff_t>(r.first + r.count));
    l.points.push_back(r.head);
    out.lines.push_back(std::move(l));
  }
  out.lines.insert(out.lines.end(), f.lines.begin(), f.lines.end());
  out.markers = f.markers;
  out.labels = f.labels;
  return out;
}

}  // namespace anim
