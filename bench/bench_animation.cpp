// bench_animation: a 10-s cobot run at 30 fps (300 frames, 1280x720) rendered to MP4 through
// anim::render(), the entry point `blocksim run --animations` and `blocksim animate` use: time
// and peak memory.
//
//   build/bench/bench_animation [--frames N] [--gif] [--html] [--out FILE]
//
// The run is made here: a log at 1 ms rows (10,000 rows for 300 frames) of the columns a
// chapter 5 experiment logs (X, Y, theta, l1..l3, phi1..phi3, X_ref, Y_ref, theta_ref, s),
// the robot following a figure eight while its modules resize, resolved against
// <animation id="bench" kind="cobot" fps="30"/> with its defaults (the reference path and the
// ghost drawn, the whole centre path as trail). Printed: the frames, the wall seconds of
// render(), the CPU seconds of this process (scene, drawing, piping) and of ffmpeg, the peak
// RSS of this process before render() (the log) and after it, and of ffmpeg, the file's size,
// and the heap allocations inside render() for N and for N/10 frames: operator new (this
// program's and the C++ library's: the same for both but for the fixed part, which grows with
// the log; the program exits 1 when frames allocate) and malloc, calloc and realloc (Cairo's
// own too: its path and stroke buffers, per drawing call).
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

#include "anim/animation_spec.h"
#include "anim/render.h"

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

constexpr double kPi = 3.14159265358979323846;
constexpr double kRowStep = 1e-3;  // s between logged rows

// A cobot run of `duration` seconds at kRowStep, under the chapter 5 column names.
engine::Log cobot_run(double duration) {
  engine::Log log;
  log.columns = {"t", "s", "X", "Y", "theta", "l1", "l2", "l3", "phi1", "phi2", "phi3",
                 "X_ref", "Y_ref", "theta_ref"};
  const long long rows = std::llround(duration / kRowStep) + 1;
  log.data.reserve(static_cast<std::size_t>(rows) * log.columns.size());
  for (long long r = 0; r < rows; ++r) {
    const double t = r * kRowStep;
    const double X = 1.5 * std::sin(0.4 * t), Y = 1.0 * std::sin(0.8 * t);  // a figure eight
    const double theta = 0.3 * t;
    log.data.insert(log.data.end(), {t, 0.1 * t, X, Y, theta});
    for (int i = 0; i < 3; ++i) log.data.push_back(0.35 + 0.1 * std::sin(t + i));  // resizing
    for (int i = 0; i < 3; ++i) log.data.push_back(theta + i * 2 * kPi / 3 + 0.5 * std::sin(2 * t));
    log.data.insert(log.data.end(), {X + 0.02 * std::sin(3 * t), Y, theta});
  }
  return log;
}

anim::ResolvedAnimation declaration(const engine::Log& log) {
  engine::ExtraElement e;
  e.tag = "animation";
  e.attributes = {{"id", "bench"}, {"kind", "cobot"}, {"fps", "30"}};
  return anim::resolve(anim::parse_animation(e), log.columns, nullptr);
}

double seconds(const timeval& tv) { return tv.tv_sec + tv.tv_usec * 1e-6; }

}  // namespace

int main(int argc, char** argv) {
  int frames = 300;
  std::string ext = ".mp4";
  std::string out;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--frames") == 0 && i + 1 < argc) {
      frames = std::atoi(argv[++i]);
    } else if (std::strcmp(argv[i], "--gif") == 0) {
      ext = ".gif";
    } else if (std::strcmp(argv[i], "--html") == 0) {
      ext = ".html";
    } else if (std::strcmp(argv[i], "--out") == 0 && i + 1 < argc) {
      out = argv[++i];
    } else {
      std::fprintf(stderr, "usage: bench_animation [--frames N] [--gif] [--html] [--out FILE]\n");
      return 2;
    }
  }
  if (frames < 10) frames = 10;
  namespace fs = std::filesystem;
  const bool keep = !out.empty();
  const fs::path dir = fs::temp_directory_path() / ("blocksim_bench_animation_" + std::to_string(::getpid()));
  if (!keep) {
    fs::create_directories(dir);
    out = (dir / ("bench" + ext)).string();
  }

  try {
    // frames N = duration * fps + 1 at fps 30, speed 1
    const double fps = 30;
    const engine::Log small_log = cobot_run((frames / 10 - 1) / fps);
    const engine::Log log = cobot_run((frames - 1) / fps);
    const anim::ResolvedAnimation small = declaration(small_log), a = declaration(log);

    // Allocations inside render() for a tenth of the frames: the fixed part.
    long news0 = g_news.load(), mallocs0 = g_mallocs.load();
    anim::render(small, small_log, out);
    const long small_news = g_news.load() - news0, small_mallocs = g_mallocs.load() - mallocs0;

    rusage self0{}, kids0{};
    getrusage(RUSAGE_SELF, &self0);
    getrusage(RUSAGE_CHILDREN, &kids0);
    news0 = g_news.load();
    mallocs0 = g_mallocs.load();
    const auto t1 = Clock::now();
    anim::render(a, log, out);
    const double render_s = std::chrono::duration<double>(Clock::now() - t1).count();
    const long news = g_news.load() - news0, mallocs = g_mallocs.load() - mallocs0;
    rusage self1{}, kids1{};
    getrusage(RUSAGE_SELF, &self1);
    getrusage(RUSAGE_CHILDREN, &kids1);
    const double self_cpu = seconds(self1.ru_utime) + seconds(self1.ru_stime) -
                            seconds(self0.ru_utime) - seconds(self0.ru_stime);
    const double kids_cpu = seconds(kids1.ru_utime) + seconds(kids1.ru_stime) -
                            seconds(kids0.ru_utime) - seconds(kids0.ru_stime);
    std::printf("%d frames %dx%d -> %s (log: %lld rows)\n", frames, a.spec.width, a.spec.height,
                ext.c_str() + 1, log.rows());
    std::printf("render wall        %8.3f s\n", render_s);
    std::printf("CPU this process   %8.3f s (scene, drawing, piping)\n", self_cpu);
    std::printf("CPU ffmpeg         %8.3f s%s\n", kids_cpu, ext == ".gif" ? " (both passes)" : "");
    std::printf("peak RSS process   %8.1f MiB (%.1f MiB before render)\n", self1.ru_maxrss / 1024.0,
                self0.ru_maxrss / 1024.0);
    std::printf("peak RSS ffmpeg    %8.1f MiB (largest child)\n", kids1.ru_maxrss / 1024.0);
    std::printf("file size          %8.2f MiB\n", fs::file_size(out) / (1024.0 * 1024.0));
    std::printf("operator new in render   %ld for %d frames, %ld for %d: %.1f a frame\n", news,
                frames, small_news, frames / 10,
                static_cast<double>(news - small_news) / (frames - frames / 10));
    std::printf("malloc (Cairo's too)     %ld for %d frames, %ld for %d: %.1f a frame\n", mallocs,
                frames, small_mallocs, frames / 10,
                static_cast<double>(mallocs - small_mallocs) / (frames - frames / 10));
    if (!keep) fs::remove_all(dir);
    // Exit 1 when making and drawing frames allocates through operator new: more than one
    // allocation in ten frames beyond the fixed part (which grows with the log's length only).
    return (news - small_news) * 10 < frames - frames / 10 ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_animation: %s\n", e.what());
    if (!keep) fs::remove_all(dir);
    return 1;
  }
}
