// bench_animation: a 10-s run at 30 fps (300 frames, 1280x720) drawn with anim/raster.h and
// encoded by anim/video.h: time and peak memory.
//
//   build/bench/bench_animation [--frames N] [--gif] [--out FILE]
//
// The scene is made here, of the size of a cobot animation: a reference path of 2,000 points,
// the robot centre's trail (growing to one point per frame), a ghost and a body outline of
// three wheel modules, three wheel segments, four markers and two labels per frame. Printed:
// the frames, the seconds to make the scene, the wall seconds of write_video(), the CPU seconds
// of this process (drawing and piping) and of ffmpeg, the peak RSS of this process and of
// ffmpeg, the file's size, and the heap allocations inside write_video() for N and for N/10
// frames: operator new (this program's and the C++ library's: equal for both, drawing and
// piping a frame allocate nothing; the program exits 1 otherwise) and malloc, calloc and
// realloc (Cairo's own too: its path and stroke buffers, per drawing call).
#include <sys/resource.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <new>
#include <string>

#include "anim/video.h"

// ---- allocation counting (glibc): every heap allocation, C and C++ (Cairo's too), goes
// through malloc; this program's C++ code and the C++ library's through operator new --------
namespace {
std::atomic<long> g_mallocs{0}, g_news{0};
}
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t n) {
  g_news.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop
extern "C" void* __libc_malloc(std::size_t);
extern "C" void* __libc_calloc(std::size_t, std::size_t);
extern "C" void* __libc_realloc(void*, std::size_t);
extern "C" void* malloc(std::size_t n) {
  g_mallocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(n);
}
extern "C" void* calloc(std::size_t a, std::size_t b) {
  g_mallocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(a, b);
}
extern "C" void* realloc(void* p, std::size_t n) {
  g_mallocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, n);
}

namespace {

using Clock = std::chrono::steady_clock;
using Eigen::Vector3d;

constexpr double kPi = 3.14159265358979323846;

double seconds(const timeval& tv) { return tv.tv_sec + tv.tv_usec * 1e-6; }

Vector3d path_at(double t) {  // a figure eight, 3 m by 2 m
  return {1.5 * std::sin(0.4 * t), 1.0 * std::sin(0.8 * t), 0};
}

anim::Animation scene(int frames) {
  anim::Animation a;
  a.id = "bench";
  a.kind = "cobot";
  a.fps = 30;
  a.view.kind = anim::ViewKind::kTop;
  a.view.lo = {-2.2, -1.6, 0};
  a.view.hi = {2.2, 1.6, 0};
  anim::Polyline reference;
  reference.role = "reference";
  reference.color = "#9e9e9e";
  reference.dashed = true;
  for (int i = 0; i < 2000; ++i) reference.points.push_back(path_at(i * 10.0 / 1999));
  anim::Polyline trail;
  trail.role = "path";
  trail.color = "#1f77b4";
  trail.width = 2;
  for (int k = 0; k < frames; ++k) {
    const double t = k / a.fps;
    anim::Frame f;
    f.t = t;
    const Vector3d c = path_at(t);
    trail.points.push_back(c);
    f.lines.push_back(reference);
    f.lines.push_back(trail);
    anim::Polyline ghost, body;
    ghost.role = "ghost";
    ghost.color = "#bdbdbd";
    ghost.dashed = true;
    ghost.closed = true;
    body.role = "body";
    body.color = "#d62728";
    body.width = 3;
    body.closed = true;
    const double heading = 0.3 * t;
    for (int i = 0; i < 3; ++i) {
      const double alpha = heading + i * 2 * kPi / 3;
      const double l = 0.35 + 0.1 * std::sin(t + i);  // resizing modules
      const Vector3d w = c + l * Vector3d(std::cos(alpha), std::sin(alpha), 0);
      ghost.points.push_back(c + 0.35 * Vector3d(std::cos(alpha), std::sin(alpha), 0));
      body.points.push_back(w);
      anim::Polyline wheel;
      wheel.role = "wheel_" + std::to_string(i + 1);
      wheel.width = 5;
      wheel.color = "#212121";
      const double phi = alpha + 0.5 * std::sin(2 * t);
      const Vector3d half = 0.06 * Vector3d(std::cos(phi), std::sin(phi), 0);
      wheel.points = {w - half, w + half};
      f.lines.push_back(std::move(wheel));
      f.markers.push_back(anim::Marker{w, "#212121", 3, "contact_" + std::to_string(i + 1)});
    }
    f.lines.push_back(std::move(ghost));
    f.lines.push_back(std::move(body));
    f.markers.push_back(anim::Marker{c, "#1f77b4", 5, "centre"});
    char text[64];
    std::snprintf(text, sizeof text, "t = %.2f s", t);
    f.labels.push_back(anim::Label{text, "top-left"});
    std::snprintf(text, sizeof text, "s = %.3f", t / 10);
    f.labels.push_back(anim::Label{text, "top-right"});
    a.frames.push_back(std::move(f));
  }
  return a;
}

}  // namespace

int main(int argc, char** argv) {
  int frames = 300;
  bool gif = false;
  std::string out;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--frames") == 0 && i + 1 < argc) {
      frames = std::atoi(argv[++i]);
    } else if (std::strcmp(argv[i], "--gif") == 0) {
      gif = true;
    } else if (std::strcmp(argv[i], "--out") == 0 && i + 1 < argc) {
      out = argv[++i];
    } else {
      std::fprintf(stderr, "usage: bench_animation [--frames N] [--gif] [--out FILE]\n");
      return 2;
    }
  }
  if (frames < 10) frames = 10;
  namespace fs = std::filesystem;
  const bool keep = !out.empty();
  if (!keep)
    out = (fs::temp_directory_path() /
           ("blocksim_bench_animation_" + std::to_string(::getpid()) + (gif ? ".gif" : ".mp4")))
              .string();

  try {
    // Allocations inside write_video() for a tenth of the frames: the fixed part.
    const anim::Animation small = scene(frames / 10);
    long news0 = g_news.load(), mallocs0 = g_mallocs.load();
    anim::write_video(small, out);
    const long small_news = g_news.load() - news0, small_mallocs = g_mallocs.load() - mallocs0;

    const auto t0 = Clock::now();
    const anim::Animation a = scene(frames);
    const double make_s = std::chrono::duration<double>(Clock::now() - t0).count();
    rusage self0{}, kids0{};
    getrusage(RUSAGE_SELF, &self0);
    getrusage(RUSAGE_CHILDREN, &kids0);
    news0 = g_news.load();
    mallocs0 = g_mallocs.load();
    const auto t1 = Clock::now();
    anim::write_video(a, out);
    const double write_s = std::chrono::duration<double>(Clock::now() - t1).count();
    const long news = g_news.load() - news0, mallocs = g_mallocs.load() - mallocs0;
    rusage self1{}, kids1{};
    getrusage(RUSAGE_SELF, &self1);
    getrusage(RUSAGE_CHILDREN, &kids1);
    const double self_cpu = seconds(self1.ru_utime) + seconds(self1.ru_stime) -
                            seconds(self0.ru_utime) - seconds(self0.ru_stime);
    const double kids_cpu = seconds(kids1.ru_utime) + seconds(kids1.ru_stime) -
                            seconds(kids0.ru_utime) - seconds(kids0.ru_stime);
    std::printf("%d frames %dx%d -> %s\n", frames, a.width, a.height, gif ? "GIF" : "MP4");
    std::printf("scene made in      %8.3f s\n", make_s);
    std::printf("write_video wall   %8.3f s\n", write_s);
    std::printf("CPU this process   %8.3f s (drawing, piping)\n", self_cpu);
    std::printf("CPU ffmpeg         %8.3f s%s\n", kids_cpu, gif ? " (both passes)" : "");
    std::printf("peak RSS process   %8.1f MiB\n", self1.ru_maxrss / 1024.0);
    std::printf("peak RSS ffmpeg    %8.1f MiB (largest child)\n", kids1.ru_maxrss / 1024.0);
    std::printf("file size          %8.2f MiB\n", fs::file_size(out) / (1024.0 * 1024.0));
    std::printf("operator new in write_video   %ld for %d frames, %ld for %d\n", news, frames,
                small_news, frames / 10);
    std::printf("malloc (Cairo's too)          %ld for %d frames, %ld for %d: %.1f a frame\n",
                mallocs, frames, small_mallocs, frames / 10,
                static_cast<double>(mallocs - small_mallocs) / (frames - frames / 10));
    if (!keep) fs::remove(out);
    return news == small_news ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_animation: %s\n", e.what());
    return 1;
  }
}
