#include "anim/html.h"

#include <algorithm>
#include <atomic>
#include <limits>
#include <charconv>
#include <cmath>
#include <map>
#include <stdexcept>

#include "engine/infra/file_read.h"
#include "engine/infra/text.h"
#include "engine/output/output.h"

namespace anim {
namespace {

namespace fs = std::filesystem;

// 7 significant digits: 1 µm on a 10 m workspace, far below a pixel; keeps the page small.
void put_number(std::string& o, double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 7);
  o.append(buf, r.ptr);
}

void put_xyz(std::string& o, const Eigen::Vector3d& p) {
  put_number(o, p.x());
  o += ',';
  put_number(o, p.y());
  o += ',';
  put_number(o, p.z());
}

void put_vec(std::string& o, const Eigen::Vector3d& p) {
  o += '[';
  put_xyz(o, p);
  o += ']';
}

std::string frame_name(const Animation& a, std::size_t k, double t) {
  return "animation '" + a.id + "': frame " + std::to_string(k) + " (t = " +
         engine::format_double(t) + " s)";
}

void demand_finite(const std::string& where, const std::string& what, const Eigen::Vector3d& p) {
  if (!p.allFinite())
    throw std::invalid_argument(where + ": " + what + " has a point that is not finite (" +
                                engine::format_double(p.x()) + ", " + engine::format_double(p.y()) +
                                ", " + engine::format_double(p.z()) + ")");
}

// The style of a track: its first appearance's.
struct TrackStyle {
  std::string role, color;
  double width = 1;
  bool dashed = false;
};

// The matching of primitives across frames: the n-th primitive of a role in a frame is the
// n-th of that role in every other frame.
struct Tracks {
  std::map<std::pair<std::string, int>, int> index;
  std::vector<TrackStyle> style;
  std::vector<int> max_points;

  // The track of a primitive of `role` in the frame, given the counts of roles seen so far in
  // that frame.
  int track(const std::string& role, std::map<std::string, int>& seen, const std::string& color,
            double width, bool dashed, int points) {
    const int rank = seen[role]++;
    auto [it, added] = index.try_emplace({role, rank}, static_cast<int>(style.size()));
    if (added) {
      style.push_back({role, color, width, dashed});
      max_points.push_back(0);
    }
    max_points[it->second] = std::max(max_points[it->second], points);
    return it->second;
  }
};

std::string js_escape_json(const std::string& json) {
  // Inside <script>, "</script" would end the element and "<!--" change how it is read: every
  // "<" (in this JSON only ever inside a string) is written as the escape \u003c.
  std::string o;
  o.reserve(json.size());
  for (char c : json) {
    if (c == '<') o += "\\u003c";
    else o += c;
  }
  return o;
}

std::string html_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '&': o += "&amp;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

// The page around the JSON; @TITLE@, @SCRIPTS@ and @DATA@ are replaced.
constexpr const char* kPage = R"PAGE(<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<link rel="icon" href="data:,">
<title>@TITLE@</title>
<style>
  html, body { margin: 0; height: 100%; overflow: hidden; background: #ffffff;
               font: 14px/1.35 sans-serif; color: #222222; }
  #view { position: absolute; left: 0; top: 0; right: 0; bottom: 44px; }
  body.noui #view { bottom: 0; }
  #view canvas { display: block; width: 100%; height: 100%; }
  .corner { position: absolute; white-space: pre; padding: 6px 10px; pointer-events: none;
            background: rgba(255, 255, 255, 0.75); }
  .corner:empty { display: none; }
  #top-left { left: 0; top: 0; } #top-right { right: 0; top: 0; text-align: right; }
  #bottom-left { left: 0; bottom: 0; } #bottom-right { right: 0; bottom: 0; text-align: right; }
  #controls { position: absolute; left: 0; right: 0; bottom: 0; height: 44px; display: flex;
              align-items: center; gap: 10px; padding: 0 12px; box-sizing: border-box;
              border-top: 1px solid #cccccc; background: #f6f6f6; }
  #controls button { width: 5em; }
  #slider { flex: 1; }
  #time { font-variant-numeric: tabular-nums; min-width: 11em; text-align: right; }
  body.noui #controls, body.noui .corner { display: none; }
  #message { position: absolute; left: 20px; top: 20px; color: #a00000; }
</style>
@SCRIPTS@
</head>
<body>
<div id="view">
  <div class="corner" id="top-left"></div><div class="corner" id="top-right"></div>
  <div class="corner" id="bottom-left"></div><div class="corner" id="bottom-right"></div>
</div>
<div id="controls">
  <button id="play" type="button">Play</button>
  <input id="slider" type="range" min="0" max="0" step="1" value="0" aria-label="frame">
  <span id="time"></span>
</div>
<script type="application/json" id="blocksim-animation">@DATA@</script>
<script>
(function () {
  "use strict";
  var A = JSON.parse(document.getElementById("blocksim-animation").textContent);
  var params = new URLSearchParams(window.location.search);
  if (params.get("ui") === "0") document.body.classList.add("noui");
  var view = document.getElementById("view");
  var slider = document.getElementById("slider");
  var timeText = document.getElementById("time");
  var playButton = document.getElementById("play");
  var corners = {};
  ["top-left", "top-right", "bottom-left", "bottom-right"].forEach(function (c) {
    corners[c] = document.getElementById(c);
  });
  var N = A.frames.length;
  slider.max = String(N - 1);
  var tEnd = A.frames[N - 1].t;

  var renderer;
  try {
    renderer = new THREE.WebGLRenderer({ antialias: true });
  } catch (e) {
    var m = document.createElement("div");
    m.id = "message";
    m.textContent = "This viewer needs WebGL, which this browser does not provide.";
    document.body.appendChild(m);
    return;
  }
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.setClearColor(0xffffff, 1);
  view.insertBefore(renderer.domElement, view.firstChild);

  var lo = new THREE.Vector3(A.view.lo[0], A.view.lo[1], A.view.lo[2]);
  var hi = new THREE.Vector3(A.view.hi[0], A.view.hi[1], A.view.hi[2]);
  var size = new THREE.Vector3().subVectors(hi, lo);
  var span = Math.max(size.length(), 1e-3);
  var centre = new THREE.Vector3().addVectors(lo, hi).multiplyScalar(0.5);
  var top = A.view.kind === "top";
  var camera, halfX, halfY;
  if (top) {
    // Equal scales on x and y, the bounds fit with a margin of 5 % on each side.
    halfX = Math.max(size.x, 1e-3) * 0.55;
    halfY = Math.max(size.y, 1e-3) * 0.55;
    camera = new THREE.OrthographicCamera(-halfX, halfX, halfY, -halfY, span * 0.01, span * 4);
    camera.position.set(centre.x, centre.y, hi.z + span);
    camera.up.set(0, 1, 0);
    camera.lookAt(centre.x, centre.y, lo.z);
  } else {
    camera = new THREE.PerspectiveCamera(40, 16 / 9, span * 0.001, span * 100);
    camera.up.set(0, 0, 1);
    camera.position.set(A.view.eye[0], A.view.eye[1], A.view.eye[2]);
    camera.lookAt(A.view.target[0], A.view.target[1], A.view.target[2]);
  }
  var target = top ? new THREE.Vector3(centre.x, centre.y, lo.z)
                   : new THREE.Vector3(A.view.target[0], A.view.target[1], A.view.target[2]);

  var scene = new THREE.Scene();
  // A line of room for `count` points, hidden.
  function lineObject(spec, count) {
    var g = new THREE.BufferGeometry();
    g.setAttribute("position", new THREE.BufferAttribute(new Float32Array(count * 3), 3));
    var mat;
    if (spec.dashed) {
      g.setAttribute("lineDistance", new THREE.BufferAttribute(new Float32Array(count), 1));
      mat = new THREE.LineDashedMaterial({ color: spec.color, linewidth: spec.width,
                                           dashSize: span * 0.012, gapSize: span * 0.008 });
    } else {
      mat = new THREE.LineBasicMaterial({ color: spec.color, linewidth: spec.width });
    }
    var line = new THREE.Line(g, mat);
    line.frustumCulled = false;  // positions change every frame
    line.name = spec.role;
    line.visible = false;
    scene.add(line);
    return line;
  }
  // The distances along a dashed line of its points [from, to), from those before.
  function setDistances(line, from, to) {
    var dist = line.geometry.attributes.lineDistance;
    if (!dist) return;
    var arr = line.geometry.attributes.position.array, d = from > 0 ? dist.array[from - 1] : 0;
    for (var j = from; j < to; ++j) {
      if (j > 0) {
        var dx = arr[3 * j] - arr[3 * j - 3], dy = arr[3 * j + 1] - arr[3 * j - 2],
            dz = arr[3 * j + 2] - arr[3 * j - 1];
        d += Math.sqrt(dx * dx + dy * dy + dz * dz);
      }
      dist.array[j] = d;
    }
    dist.needsUpdate = true;
  }
  // The static lines: written once, shown in every frame.
  A.static.forEach(function (spec) {
    var n = spec.points.length / 3, line = lineObject(spec, n);
    line.geometry.attributes.position.array.set(spec.points);
    setDistances(line, 0, n);
    line.geometry.setDrawRange(0, n);
    line.visible = n > 1;
  });
  // The paths: the whole path written once, one slot more for the head; a frame shows
  // [first, first + count) and the head in the slot after them (the path's own point there is
  // put back when the head moves on).
  var paths = A.paths.map(function (spec) {
    var n = spec.points.length / 3, line = lineObject(spec, n + 1);
    line.geometry.attributes.position.array.set(spec.points);
    setDistances(line, 0, n);
    line.userData.n = n;
    line.userData.headAt = -1;
    return line;
  });
  var lines = A.lines.map(function (spec) { return lineObject(spec, spec.max); });
  var sphere = new THREE.SphereGeometry(1, 20, 14);
  var markers = A.markers.map(function (spec) {
    var mesh = new THREE.Mesh(sphere, new THREE.MeshBasicMaterial({ color: spec.color }));
    mesh.frustumCulled = false;
    mesh.name = spec.role;
    mesh.visible = false;
    mesh.userData.radius = spec.radius;
    scene.add(mesh);
    return mesh;
  });

  var current = 0;
  function showFrame(k) {
    var f = A.frames[k], i, j;
    for (i = 0; i < lines.length; ++i) lines[i].visible = false;
    for (i = 0; i < markers.length; ++i) markers[i].visible = false;
    for (i = 0; i < paths.length; ++i) paths[i].visible = false;
    for (i = 0; i < f.paths.length; ++i) {
      var r = f.paths[i], path = paths[r[0]], src = A.paths[r[0]].points;
      var ppos = path.geometry.attributes.position, parr = ppos.array, h = path.userData.headAt;
      if (h >= 0 && h < path.userData.n) {
        parr[3 * h] = src[3 * h]; parr[3 * h + 1] = src[3 * h + 1]; parr[3 * h + 2] = src[3 * h + 2];
        setDistances(path, h, h + 1);
      }
      var at = r[1] + r[2];
      parr[3 * at] = r[3]; parr[3 * at + 1] = r[4]; parr[3 * at + 2] = r[5];
      setDistances(path, at, at + 1);
      path.userData.headAt = at;
      ppos.needsUpdate = true;
      path.geometry.setDrawRange(r[1], r[2] + 1);
      path.visible = true;
    }
    for (i = 0; i < f.lines.length; ++i) {
      var e = f.lines[i], line = lines[e[0]], pts = e[1];
      var pos = line.geometry.attributes.position, arr = pos.array, n = pts.length / 3;
      for (j = 0; j < pts.length; ++j) arr[j] = pts[j];
      pos.needsUpdate = true;
      setDistances(line, 0, n);
      line.geometry.setDrawRange(0, n);
      line.material.color.set(e[2]);
      line.visible = n > 0;
    }
    for (i = 0; i < f.markers.length; ++i) {
      var mk = f.markers[i], mesh = markers[mk[0]];
      mesh.position.set(mk[1], mk[2], mk[3]);
      mesh.material.color.set(mk[4]);
      mesh.visible = true;
    }
    var text = { "top-left": [], "top-right": [], "bottom-left": [], "bottom-right": [] };
    for (i = 0; i < f.labels.length; ++i) {
      var c = text[f.labels[i][0]] ? f.labels[i][0] : "top-left";
      text[c].push(f.labels[i][1]);
    }
    for (var name in corners) corners[name].textContent = text[name].join("\n");
    current = k;
    slider.value = String(k);
    timeText.textContent = "t = " + f.t.toFixed(3) + " s / " + tEnd.toFixed(3) + " s";
    render();
  }

  // Markers keep their size in pixels: a sphere's radius in world units is the pixel radius
  // times the world length of one pixel at its depth.
  var toMarker = new THREE.Vector3(), viewDir = new THREE.Vector3();
  function worldPerPixel(p, height) {
    if (top) return (camera.top - camera.bottom) / camera.zoom / height;
    camera.getWorldDirection(viewDir);
    var depth = Math.max(toMarker.subVectors(p, camera.position).dot(viewDir), camera.near);
    return 2 * depth * Math.tan(camera.fov * Math.PI / 360) / camera.zoom / height;
  }
  var ready = false;
  function render() {
    var h = Math.max(view.clientHeight, 1);
    for (var i = 0; i < markers.length; ++i) {
      var mesh = markers[i];
      if (mesh.visible)
        mesh.scale.setScalar(mesh.userData.radius * (h / 720) * worldPerPixel(mesh.position, h));
    }
    renderer.render(scene, camera);
    ready = true;
  }

  function resize() {
    var w = Math.max(view.clientWidth, 1), h = Math.max(view.clientHeight, 1), aspect = w / h;
    renderer.setSize(w, h, false);
    if (top) {
      var hx = halfX, hy = halfY;
      if (hx / hy > aspect) hy = hx / aspect; else hx = hy * aspect;
      camera.left = -hx; camera.right = hx; camera.top = hy; camera.bottom = -hy;
    } else {
      camera.aspect = aspect;
    }
    camera.updateProjectionMatrix();
    render();
  }

  // Orbit (perspective) or pan (top view) and zoom: three.js' OrbitControls when it is beside
  // the page, else the same gestures here: drag turns about the target (pans in the top view),
  // shift-drag or the right button pans, the wheel zooms.
  if (THREE.OrbitControls) {
    var controls = new THREE.OrbitControls(camera, renderer.domElement);
    controls.target.copy(target);
    controls.screenSpacePanning = true;
    if (top) {
      controls.enableRotate = false;
      controls.mouseButtons.LEFT = THREE.MOUSE.PAN;
    }
    controls.update();
    controls.addEventListener("change", render);
  } else {
    var el = renderer.domElement, drag = null;
    var offset = new THREE.Vector3(), right = new THREE.Vector3(), upv = new THREE.Vector3();
    el.addEventListener("contextmenu", function (ev) { ev.preventDefault(); });
    el.addEventListener("pointerdown", function (ev) {
      drag = { x: ev.clientX, y: ev.clientY, pan: top || ev.shiftKey || ev.button === 2 };
      el.setPointerCapture(ev.pointerId);
    });
    el.addEventListener("pointerup", function () { drag = null; });
    el.addEventListener("pointermove", function (ev) {
      if (!drag) return;
      var dx = ev.clientX - drag.x, dy = ev.clientY - drag.y;
      drag.x = ev.clientX; drag.y = ev.clientY;
      var h = Math.max(view.clientHeight, 1);
      if (drag.pan) {
        var s = worldPerPixel(target, h);
        right.setFromMatrixColumn(camera.matrix, 0).multiplyScalar(-dx * s);
        upv.setFromMatrixColumn(camera.matrix, 1).multiplyScalar(dy * s);
        camera.position.add(right).add(upv);
        target.add(right).add(upv);
      } else {
        offset.subVectors(camera.position, target);
        var r = offset.length();
        var az = Math.atan2(offset.y, offset.x) - dx * 0.01;
        var el2 = Math.asin(Math.max(-1, Math.min(1, offset.z / r))) + dy * 0.01;
        el2 = Math.max(-1.5, Math.min(1.5, el2));
        offset.set(r * Math.cos(el2) * Math.cos(az), r * Math.cos(el2) * Math.sin(az), r * Math.sin(el2));
        camera.position.addVectors(target, offset);
      }
      camera.lookAt(target);
      camera.updateMatrixWorld();
      render();
    });
    el.addEventListener("wheel", function (ev) {
      ev.preventDefault();
      var f = Math.pow(1.1, ev.deltaY > 0 ? 1 : -1);
      if (top) {
        camera.zoom /= f;
        camera.updateProjectionMatrix();
      } else {
        offset.subVectors(camera.position, target).multiplyScalar(f);
        camera.position.addVectors(target, offset);
      }
      render();
    }, { passive: false });
  }

  // Playback: frame k is shown k / fps seconds after frame 0 (the frames are A.speed
  // simulated seconds per second of playback apart, anim/scene.h).
  var playing = false, startFrame = 0, startWall = 0;
  function tick() {
    if (!playing) return;
    var k = startFrame + Math.max(0, Math.floor((performance.now() - startWall) * A.fps / 1000));
    if (k >= N - 1) { showFrame(N - 1); pause(); return; }
    if (k !== current) showFrame(k);
    window.requestAnimationFrame(tick);
  }
  function play() {
    if (playing) return;
    if (current >= N - 1) showFrame(0);
    playing = true;
    playButton.textContent = "Pause";
    startFrame = current;
    startWall = performance.now();
    window.requestAnimationFrame(tick);
  }
  function pause() {
    playing = false;
    playButton.textContent = "Play";
  }
  playButton.addEventListener("click", function () { if (playing) pause(); else play(); });
  slider.addEventListener("input", function () { pause(); showFrame(parseInt(slider.value, 10)); });
  window.addEventListener("keydown", function (ev) {
    if (ev.key === " " && ev.target === document.body) { ev.preventDefault(); playButton.click(); }
  });

  function frameAt(t) {
    var best = 0;
    for (var k = 1; k < N; ++k)
      if (Math.abs(A.frames[k].t - t) < Math.abs(A.frames[best].t - t)) best = k;
    return best;
  }
  function clampFrame(k) { return Math.max(0, Math.min(N - 1, Math.round(k) || 0)); }

  var projected = new THREE.Vector3();
  window.blocksimViewer = {
    frameCount: N,
    frame: function () { return current; },
    setFrame: function (k) { pause(); showFrame(clampFrame(k)); },
    setTime: function (t) { pause(); showFrame(frameAt(t)); },
    play: play,
    pause: pause,
    playing: function () { return playing; },
    project: function (x, y, z) {
      projected.set(x, y, z).project(camera);
      var r = renderer.domElement.getBoundingClientRect();
      return [r.left + (projected.x + 1) / 2 * r.width, r.top + (1 - projected.y) / 2 * r.height];
    },
    get ready() { return ready; }
  };

  window.addEventListener("resize", resize);
  resize();
  var start = 0;
  if (params.has("frame")) start = clampFrame(parseFloat(params.get("frame")));
  else if (params.has("t")) start = frameAt(parseFloat(params.get("t")));
  showFrame(start);
  if (params.get("play") === "1") play();
})();
</script>
</body>
</html>
)PAGE";

void replace_once(std::string& s, const std::string& key, const std::string& value) {
  const auto at = s.find(key);
  s.replace(at, key.size(), value);
}

std::string colour_or_default(const std::string& c) { return c.empty() ? "#333333" : c; }

}  // namespace

namespace {

// A whole polyline's points, flat x, y, z (a closed one's first point again at its end).
void put_points(std::string& o, const Polyline& l) {
  o += '[';
  for (std::size_t j = 0; j < l.points.size(); ++j) {
    if (j) o += ',';
    put_xyz(o, l.points[j]);
  }
  if (l.closed && !l.points.empty()) {
    o += ',';
    put_xyz(o, l.points.front());
  }
  o += ']';
}

void put_fixed(std::string& o, const std::vector<Polyline>& lines) {
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const Polyline& l = lines[i];
    if (i) o += ',';
    o += "{\"role\":" + engine::json_string(l.role) +
         ",\"color\":" + engine::json_string(colour_or_default(l.color)) + ",\"width\":";
    put_number(o, l.width);
    o += std::string(",\"dashed\":") + (l.dashed ? "true" : "false") + ",\"points\":";
    put_points(o, l);
    o += '}';
  }
}

// `x` rounded up to 3 significant digits.
double round_up_3(double x) {
  if (!(x > 0) || !std::isfinite(x)) return x;
  const int e = static_cast<int>(std::floor(std::log10(x))) - 2;
  if (e >= 0) {
    const double u = std::pow(10.0, e);
    return std::ceil(x / u * (1 - 1e-12)) * u;
  }
  const double p = std::pow(10.0, -e);
  return std::ceil(x * p * (1 - 1e-12)) / p;
}

std::string mib(std::size_t bytes) {
  return engine::text::format_number(std::round(bytes / (1024.0 * 1024.0) * 10) / 10) + " MiB";
}

std::string json_of(const Animation& a, FrameSource& frames, const std::atomic<bool>* stop,
                    std::size_t max_bytes) {
  const std::size_t n = frames.size();
  if (n == 0) throw std::invalid_argument("animation '" + a.id + "' has no frames");
  if (!(a.fps > 0) || !std::isfinite(a.fps))
    throw std::invalid_argument("animation '" + a.id + "': fps must be positive, got " +
                                engine::format_double(a.fps));
  if (!(a.speed > 0) || !std::isfinite(a.speed))
    throw std::invalid_argument("animation '" + a.id + "': speed must be positive, got " +
                                engine::format_double(a.speed));
  const std::string where = "animation '" + a.id + "'";
  for (const Polyline& l : a.static_lines)
    for (const auto& p : l.points) demand_finite(where, "static line '" + l.role + "'", p);
  for (const Polyline& l : a.paths)
    for (const auto& p : l.points) demand_finite(where, "path '" + l.role + "'", p);

  // The part before the tracks: written first, counted in the size.
  std::string head;
  head += "{\"id\":" + engine::json_string(a.id) + ",\"kind\":" + engine::json_string(a.kind);
  head += ",\"fps\":";
  put_number(head, a.fps);
  head += ",\"speed\":";
  put_number(head, a.speed);
  head += ",\"width\":" + std::to_string(a.width) + ",\"height\":" + std::to_string(a.height);
  head += ",\"view\":{\"kind\":";
  head += a.view.kind == ViewKind::kTop ? "\"top\"" : "\"perspective\"";
  head += ",\"lo\":";
  put_vec(head, a.view.lo);
  head += ",\"hi\":";
  put_vec(head, a.view.hi);
  head += ",\"eye\":";
  put_vec(head, a.view.eye);
  head += ",\"target\":";
  put_vec(head, a.view.target);
  head += "},\"static\":[";
  put_fixed(head, a.static_lines);
  head += "],\"paths\":[";
  put_fixed(head, a.paths);
  head += "]";

  // The frames, one at a time; their tracks found on the way.
  Tracks lt, mt;
  std::string body;
  Frame f;
  const auto too_large = [&](std::size_t k) {
    // bytes a frame so far: the frames that fit, and the speed that makes that many
    const double per_frame = static_cast<double>(body.size()) / static_cast<double>(k + 1);
    const double tracks = 96.0 * static_cast<double>(lt.style.size() + mt.style.size() + 1);
    const double room = static_cast<double>(max_bytes) - static_cast<double>(head.size()) - tracks;
    std::string fit;
    if (room > per_frame && n > 1) {
      const double frames_fit = std::floor(room / per_frame);
      if (frames_fit >= 2)
        fit = "; speed=\"" +
              engine::text::format_number(round_up_3(a.speed * static_cast<double>(n - 1) / (frames_fit - 1))) +
              "\" fits";
    }
    return std::invalid_argument(where + ": the viewer page of its " + std::to_string(n) +
                                 " frames would be larger than " + mib(max_bytes) +
                                 " (reached at frame " + std::to_string(k) + ")" + fit);
  };
  if (head.size() > max_bytes) throw too_large(0);
  for (std::size_t k = 0; k < n; ++k) {
    if (stop && stop->load()) throw Interrupted(where + " interrupted");
    frames.frame(k, f);
    const std::string at = frame_name(a, k, f.t);
    if (k) body += ',';
    body += "\n{\"t\":";
    put_number(body, f.t);
    body += ",\"lines\":[";
    std::map<std::string, int> seen;
    for (std::size_t i = 0; i < f.lines.size(); ++i) {
      const Polyline& l = f.lines[i];
      for (const auto& p : l.points) demand_finite(at, "line '" + l.role + "'", p);
      const int np = static_cast<int>(l.points.size()) + (l.closed && !l.points.empty() ? 1 : 0);
      const int track = lt.track(l.role, seen, colour_or_default(l.color), l.width, l.dashed, np);
      if (i) body += ',';
      body += '[' + std::to_string(track) + ',';
      put_points(body, l);
      body += ',' + engine::json_string(colour_or_default(l.color)) + ']';
    }
    body += "],\"markers\":[";
    seen.clear();
    for (std::size_t i = 0; i < f.markers.size(); ++i) {
      const Marker& m = f.markers[i];
      demand_finite(at, "marker '" + m.role + "'", m.p);
      const int track = mt.track(m.role, seen, colour_or_default(m.color), m.radius, false, 1);
      if (i) body += ',';
      body += '[' + std::to_string(track) + ',';
      put_xyz(body, m.p);
      body += ',' + engine::json_string(colour_or_default(m.color)) + ']';
    }
    body += "],\"labels\":[";
    for (std::size_t i = 0; i < f.labels.size(); ++i) {
      if (i) body += ',';
      body += '[' + engine::json_string(f.labels[i].corner) + ',' + engine::json_string(f.labels[i].text) + ']';
    }
    body += "],\"paths\":[";
    for (std::size_t i = 0; i < f.reveals.size(); ++i) {
      const PathReveal& r = f.reveals[i];
      if (r.path >= a.paths.size() || r.first + r.count > a.paths[r.path].points.size())
        throw std::invalid_argument(at + ": reveals points the path does not have");
      demand_finite(at, "the head of path '" + a.paths[r.path].role + "'", r.head);
      if (i) body += ',';
      body += '[' + std::to_string(r.path) + ',' + std::to_string(r.first) + ',' +
              std::to_string(r.count) + ',';
      put_xyz(body, r.head);
      body += ']';
    }
    body += "]}";
    if (head.size() + body.size() > max_bytes) throw too_large(k);
  }

  std::string o = std::move(head);
  o += ",\"lines\":[";
  for (std::size_t t = 0; t < lt.style.size(); ++t) {
    const TrackStyle& l = lt.style[t];
    if (t) o += ',';
    o += "{\"role\":" + engine::json_string(l.role) + ",\"color\":" + engine::json_string(l.color) +
         ",\"width\":";
    put_number(o, l.width);
    o += std::string(",\"dashed\":") + (l.dashed ? "true" : "false") +
         ",\"max\":" + std::to_string(lt.max_points[t]) + "}";
  }
  o += "],\"markers\":[";
  for (std::size_t t = 0; t < mt.style.size(); ++t) {
    const TrackStyle& m = mt.style[t];
    if (t) o += ',';
    o += "{\"role\":" + engine::json_string(m.role) + ",\"color\":" + engine::json_string(m.color) +
         ",\"radius\":";
    put_number(o, m.width);
    o += '}';
  }
  o += "],\"frames\":[";
  o += body;
  o += "]}";
  if (o.size() > max_bytes) throw too_large(n - 1);
  return o;
}

}  // namespace

std::string viewer_json(const Animation& a) {
  StoredFrames frames(a.frames);
  return json_of(a, frames, nullptr, std::numeric_limits<std::size_t>::max());
}

std::string viewer_json(const Animation& header, FrameSource& frames, const std::atomic<bool>* stop,
                        std::size_t max_bytes) {
  return json_of(header, frames, stop, max_bytes);
}

namespace {

std::string page_with(const std::string& json, const std::string& id, const std::string& scripts) {
  std::string page = kPage;
  const std::string data = js_escape_json(json);
  replace_once(page, "@TITLE@", html_escape(id.empty() ? std::string("blocksim animation") : id));
  replace_once(page, "@SCRIPTS@", scripts);
  replace_once(page, "@DATA@", data);
  return page;
}

// The <script> elements loading three.js from `url` (a relative URL prefix; "" = the page's
// folder).
std::string viewer_scripts(bool orbit_controls, const std::string& url = "") {
  const std::string u = html_escape(url);
  std::string scripts = "<script src=\"" + u + "three.min.js\"></script>";
  if (orbit_controls) scripts += "\n<script src=\"" + u + "OrbitControls.js\"></script>";
  return scripts;
}

struct ThreeFiles {
  fs::path three, orbit;  // orbit empty when not installed
};

ThreeFiles find_three(const ViewerOptions& options) {
  ThreeFiles f;
  f.three = options.three_dir / "three.min.js";
  if (!fs::is_regular_file(f.three)) f.three = options.three_dir / "build" / "three.min.js";
  if (!fs::is_regular_file(f.three))
    throw std::runtime_error("three.js not found (no three.min.js in " + options.three_dir.string() +
                             "): install the Debian package libjs-three");
  const fs::path orbit = options.three_dir / "examples" / "js" / "controls" / "OrbitControls.js";
  if (fs::is_regular_file(orbit)) f.orbit = orbit;
  return f;
}

std::string read_script(const fs::path& from) {
  return engine::read_regular_file(from.string(), engine::kMaxDataFileBytes, "three.js file");
}

// A script's text inside <script>: "</script" (any case) would end the element; "<\/" is the
// same string to JavaScript.
std::string inline_script(const std::string& text) {
  std::string o;
  o.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '<' && i + 1 < text.size() && text[i + 1] == '/') {
      o += "<\\/";
      ++i;
    } else {
      o += text[i];
    }
  }
  return "<script>" + o + "</script>";
}

}  // namespace

std::string viewer_html(const Animation& a, bool orbit_controls) {
  return page_with(viewer_json(a), a.id, viewer_scripts(orbit_controls));
}

std::string standalone_viewer_html(const Animation& a, const ViewerOptions& options) {
  StoredFrames frames(a.frames);
  return standalone_viewer_html(a, frames, options);
}

std::string standalone_viewer_html(const Animation& header, FrameSource& frames,
                                   const ViewerOptions& options, const std::atomic<bool>* stop) {
  const ThreeFiles f = find_three(options);
  std::string scripts = inline_script(read_script(f.three));
  if (!f.orbit.empty()) scripts += "\n" + inline_script(read_script(f.orbit));
  const std::size_t room = options.max_bytes > scripts.size() ? options.max_bytes - scripts.size() : 0;
  return page_with(json_of(header, frames, stop, room), header.id, scripts);
}

void copy_three(const fs::path& dir, const ViewerOptions& options) {
  const ThreeFiles f = find_three(options);
  engine::write_file_atomic((dir / "three.min.js").string(), read_script(f.three));
  if (!f.orbit.empty())
    engine::write_file_atomic((dir / "OrbitControls.js").string(), read_script(f.orbit));
}

void write_viewer(const Animation& a, const fs::path& path, const ViewerOptions& options) {
  StoredFrames frames(a.frames);
  write_viewer(a, frames, path, options);
}

void write_viewer(const Animation& header, FrameSource& frames, const fs::path& path,
                  const ViewerOptions& options, const std::atomic<bool>* stop) {
  const ThreeFiles f = find_three(options);
  // throws before anything is written
  const std::string page = page_with(json_of(header, frames, stop, options.max_bytes), header.id,
                                     viewer_scripts(!f.orbit.empty(), options.three_url));
  if (!options.three_url.empty()) {  // the scripts are shared (copy_three): the page alone
    engine::write_file_atomic(path.string(), page);
    return;
  }

  const fs::path dir = path.parent_path().empty() ? fs::path(".") : path.parent_path();
  auto copy = [&](const fs::path& from, const char* name) {
    engine::write_file_atomic((dir / name).string(), read_script(from));
  };
  copy(f.three, "three.min.js");
  if (!f.orbit.empty()) copy(f.orbit, "OrbitControls.js");
  engine::write_file_atomic(path.string(), page);
}

}  // namespace anim
