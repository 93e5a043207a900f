// anim/video.h: frames to MP4 and GIF through ffmpeg, checked by decoding the files back with
// ffprobe and ffmpeg (Debian package ffmpeg): the frame count, and the first and last frames
// showing the moving marker where world_to_pixel() puts it.
#include <doctest/doctest.h>

#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>

#include "anim/animation_spec.h"
#include "anim/raster.h"
#include "anim/render.h"
#include "anim/video.h"
#include "tests/support/shell.h"

namespace fs = std::filesystem;

namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

// The marker's colour, and where it is at the first and the last frame.
constexpr int kR = 200, kG = 30, kB = 30;
const Vector3d kStart{0.5, 0.5, 0}, kEnd{3.5, 1.5, 0};

// A marker moving in a straight line from kStart (t = 0) to kEnd (t = duration), with frames
// at t_k = k * speed / fps for k = 0 .. N, N = duration * fps / speed: the frames include both
// ends of the run, so a video has N + 1 frames (a 2-s run at 15 fps, speed 1: 31 frames).
anim::Animation moving_marker(double duration, double fps, double speed, int width = 1280,
                              int height = 720) {
  anim::Animation a;
  a.id = "test";
  a.kind = "cobot";
  a.fps = fps;
  a.speed = speed;
  a.width = width;
  a.height = height;
  a.view.kind = anim::ViewKind::kTop;
  a.view.lo = {0, 0, 0};
  a.view.hi = {4, 2, 0};
  const int n = static_cast<int>(std::lround(duration * fps / speed));
  for (int k = 0; k <= n; ++k) {
    anim::Frame f;
    f.t = k * speed / fps;
    const double s = f.t / duration;
    f.markers.push_back(anim::Marker{kStart + s * (kEnd - kStart), "#c81e1e", 12, "tcp"});
    f.labels.push_back(anim::Label{"t = " + std::to_string(f.t) + " s", "top-left"});
    a.frames.push_back(std::move(f));
  }
  return a;
}

struct TempDir {
  fs::path path;
  TempDir() {
    path = fs::temp_directory_path() / ("blocksim_video_test_" + std::to_string(::getpid()));
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

// Sets (or unsets, with nullopt) an environment variable for one scope.
struct EnvVar {
  std::string name;
  std::optional<std::string> old;
  EnvVar(const char* n, const std::optional<std::string>& value) : name(n) {
    if (const char* v = std::getenv(n)) old = v;
    if (value)
      setenv(n, value->c_str(), 1);
    else
      unsetenv(n);
  }
  ~EnvVar() {
    if (old)
      setenv(name.c_str(), old->c_str(), 1);
    else
      unsetenv(name.c_str());
  }
};

// `key=value` of ffprobe's output for the first video stream, "" when absent.
std::string probe(const fs::path& file, const std::string& key) {
  const auto r = tests::run_shell("ffprobe -v error -count_frames -select_streams v:0 "
                                  "-show_entries stream=" + key +
                                  " -of default=noprint_wrappers=1:nokey=1 '" + file.string() + "'");
  std::string out = r.out;
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return r.status == 0 ? out : "ffprobe failed: " + r.out;
}

// Frame n of a video decoded back to RGB (3 bytes a pixel, rows from the top).
std::string decode_frame(const fs::path& file, int n, const fs::path& out) {
  const auto r = tests::run_shell("ffmpeg -v error -y -i '" + file.string() +
                                  "' -vf 'select=eq(n\\," + std::to_string(n) +
                                  ")' -vsync 0 -frames:v 1 -f rawvideo -pix_fmt rgb24 '" +
                                  out.string() + "'");
  REQUIRE_MESSAGE(r.status == 0, r.out);
  return tests::read_file(out);
}

struct Rgb {
  int r, g, b;
};

Rgb rgb_at(const std::string& img, int width, const Vector2d& q) {
  const std::size_t i =
      3 * (static_cast<std::size_t>(std::floor(q.y())) * width + static_cast<std::size_t>(std::floor(q.x())));
  REQUIRE(i + 2 < img.size());
  return {static_cast<unsigned char>(img[i]), static_cast<unsigned char>(img[i + 1]),
          static_cast<unsigned char>(img[i + 2])};
}

// Colour comparison after a lossy round trip. The tolerance of 24 levels per channel covers
// the 8-bit limited-range BT.601 conversion RGB -> YUV -> RGB (at most about 2 levels) and
// H.264's quantization of a flat area at crf 20 (a few levels), with room; chroma subsampling
// does not matter at the centre of a 12-px disc (every 2x2 chroma block there lies inside
// it). The colours compared are at least 200 levels apart in green and blue (marker 200/30/30
// against the white background), so the test cannot mistake one for the other. A GIF maps
// each colour onto a palette made from these few colours: exact or nearly so.
bool near(Rgb c, int r, int g, int b, int tol = 24) {
  return std::abs(c.r - r) <= tol && std::abs(c.g - g) <= tol && std::abs(c.b - b) <= tol;
}

bool is_marker(Rgb c) { return near(c, kR, kG, kB); }
bool is_background(Rgb c) { return near(c, 255, 255, 255); }

bool any_part_file(const fs::path& dir) {
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().string().find(".part") != std::string::npos) return true;
  return false;
}

// First and last frame of `file`: the marker at its start and end, where world_to_pixel puts
// them, and not at the other end.
void check_ends(const anim::Animation& a, const fs::path& file, const fs::path& dir) {
  const anim::Projection pr = anim::make_projection(a.view, a.width, a.height);
  const Vector2d ps = anim::world_to_pixel(pr, kStart), pe = anim::world_to_pixel(pr, kEnd);
  const int last = static_cast<int>(a.frames.size()) - 1;
  const std::string first_img = decode_frame(file, 0, dir / "first.rgb");
  const std::string last_img = decode_frame(file, last, dir / "last.rgb");
  REQUIRE(first_img.size() == static_cast<std::size_t>(3 * a.width * a.height));
  REQUIRE(last_img.size() == first_img.size());
  const Rgb f0 = rgb_at(first_img, a.width, ps), f1 = rgb_at(first_img, a.width, pe);
  const Rgb l0 = rgb_at(last_img, a.width, ps), l1 = rgb_at(last_img, a.width, pe);
  CHECK_MESSAGE(is_marker(f0), f0.r << "," << f0.g << "," << f0.b);
  CHECK_MESSAGE(is_background(f1), f1.r << "," << f1.g << "," << f1.b);
  CHECK_MESSAGE(is_background(l0), l0.r << "," << l0.g << "," << l0.b);
  CHECK_MESSAGE(is_marker(l1), l1.r << "," << l1.g << "," << l1.b);
}

}  // namespace

TEST_CASE("video: a 2-s animation at 15 fps is an H.264 MP4 of 31 frames, ends where they were") {
  TempDir dir;
  const anim::Animation a = moving_marker(2.0, 15, 1);
  REQUIRE(a.frames.size() == 31u);  // 2 s * 15 fps / speed 1, and t = 0
  const fs::path file = dir.path / "run.mp4";
  anim::write_video(a, file.string());
  CHECK(probe(file, "codec_name") == "h264");
  CHECK(probe(file, "pix_fmt") == "yuv420p");
  CHECK(probe(file, "width") == "1280");
  CHECK(probe(file, "height") == "720");
  CHECK(probe(file, "nb_read_frames") == "31");
  CHECK(probe(file, "r_frame_rate") == "15/1");
  check_ends(a, file, dir.path);
  CHECK_FALSE(any_part_file(dir.path));
}

TEST_CASE("video: speed 2 halves the frames of the same run, in the MP4 and in the GIF") {
  TempDir dir;
  const anim::Animation a = moving_marker(2.0, 15, 2, 640, 360);
  REQUIRE(a.frames.size() == 16u);  // 2 s * 15 fps / speed 2, and t = 0
  const fs::path mp4 = dir.path / "fast.mp4", gif = dir.path / "fast.GIF";
  anim::write_video(a, mp4.string());
  CHECK(probe(mp4, "nb_read_frames") == "16");
  anim::write_video(a, gif.string());
  CHECK(probe(gif, "codec_name") == "gif");
  CHECK(probe(gif, "nb_read_frames") == "16");
  check_ends(a, gif, dir.path);
  CHECK_FALSE(any_part_file(dir.path));
  // The palette's temporary image is gone too.
  for (const auto& e : fs::directory_iterator(fs::temp_directory_path()))
    if (e.path().filename().string().rfind("blocksim-palette-", 0) == 0)
      CHECK_MESSAGE(fs::last_write_time(e.path()) < fs::file_time_type::clock::now() -
                                                        std::chrono::minutes(10),
                    "palette left behind: " << e.path());
}

TEST_CASE("video: an odd image size is padded to even for H.264") {
  TempDir dir;
  const anim::Animation a = moving_marker(0.2, 10, 1, 321, 181);
  const fs::path file = dir.path / "odd.mp4";
  anim::write_video(a, file.string());
  CHECK(probe(file, "width") == "322");
  CHECK(probe(file, "height") == "182");
  CHECK(probe(file, "nb_read_frames") == "3");
}

TEST_CASE("video: ffmpeg missing or failing leaves no file and an older one as it was") {
  TempDir dir;
  const anim::Animation a = moving_marker(1.0, 10, 1, 320, 180);
  const fs::path file = dir.path / "keep.mp4";
  {
    std::ofstream older(file);
    older << "older";
  }
  {
    EnvVar env("BLOCKSIM_FFMPEG", "/nonexistent/blocksim-no-ffmpeg");
    CHECK(anim::ffmpeg_program() == "/nonexistent/blocksim-no-ffmpeg");
    try {
      anim::write_video(a, file.string());
      FAIL("no error");
    } catch (const std::runtime_error& e) {
      const std::string msg = e.what();
      CHECK_MESSAGE(msg.find("ffmpeg not found: install ffmpeg (Debian)") != std::string::npos, msg);
      CHECK_MESSAGE(msg.find(file.string()) != std::string::npos, msg);
    }
  }
  CHECK(tests::read_file(file) == "older");
  CHECK_FALSE(any_part_file(dir.path));
  {
    // `false` exits at once without reading a frame: the writes fail with EPIPE (not a
    // SIGPIPE that would end this process), and the error gives its exit status.
    EnvVar env("BLOCKSIM_FFMPEG", "false");
    try {
      anim::write_video(a, file.string());
      FAIL("no error");
    } catch (const std::runtime_error& e) {
      const std::string msg = e.what();
      CHECK_MESSAGE(msg.find("ffmpeg failed (exit status 1)") != std::string::npos, msg);
    }
  }
  CHECK(tests::read_file(file) == "older");
  CHECK_FALSE(any_part_file(dir.path));
  {
    EnvVar env("BLOCKSIM_FFMPEG", std::nullopt);
    CHECK(anim::ffmpeg_program() == "ffmpeg");
  }
}

TEST_CASE("video: refused before ffmpeg starts: the file name, no frames, fps, the size") {
  TempDir dir;
  EnvVar env("BLOCKSIM_FFMPEG", "/nonexistent/blocksim-no-ffmpeg");  // never reached
  auto message = [&](const anim::Animation& a, const std::string& name) {
    try {
      anim::write_video(a, (dir.path / name).string());
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  anim::Animation a = moving_marker(1.0, 10, 1, 320, 180);
  CHECK(message(a, "x.avi").find("must end in .mp4 or .gif") != std::string::npos);
  CHECK(message(a, "mp4").find("must end in .mp4 or .gif") != std::string::npos);
  a.fps = 0;
  CHECK(message(a, "x.mp4").find("fps must be a positive number, found 0") != std::string::npos);
  a.fps = 10;
  a.width = 0;
  CHECK(message(a, "x.mp4").find("image size 0x180 is outside") != std::string::npos);
  a.width = 320;
  a.frames.clear();
  CHECK(message(a, "x.gif").find("the animation has no frames") != std::string::npos);
  CHECK(fs::is_empty(dir.path));
}

namespace {

// The frames of an animation, one at a time, counting the frames asked for; sets `stop` once
// frame `stop_after` has been made (-1: never).
class CountingFrames final : public anim::FrameSource {
 public:
  CountingFrames(const anim::Animation& a, std::atomic<bool>& stop, long stop_after)
      : a_(a), stop_(stop), stop_after_(stop_after) {}
  std::size_t size() const override { return a_.frames.size(); }
  void frame(std::size_t k, anim::Frame& out) override {
    out = a_.frames.at(k);
    if (static_cast<long>(made) == stop_after_) stop_.store(true);
    ++made;
  }
  std::size_t made = 0;

 private:
  const anim::Animation& a_;
  std::atomic<bool>& stop_;
  long stop_after_;
};

}  // namespace

// RenderOptions::stop (a SIGINT handler's flag): checked between frames; set after 5 frames,
// the video stops there (the sixth is never made), ffmpeg is stopped, no file (no .part, no
// palette) is left and an older file stays as it was.
TEST_CASE("video: a stop flag set after 5 frames stops the render: Interrupted, no file") {
  TempDir dir;
  const anim::Animation a = moving_marker(2.0, 15, 1, 320, 180);  // 31 frames
  for (const char* name : {"stop.mp4", "stop.gif"}) {
    const fs::path file = dir.path / name;
    {
      std::ofstream older(file);
      older << "older";
    }
    std::atomic<bool> stop{false};
    CountingFrames frames(a, stop, 4);
    CHECK_THROWS_AS(anim::write_video(a, frames, file.string(), &stop), anim::Interrupted);
    CHECK(frames.made == 5);
    CHECK(tests::read_file(file) == "older");
    CHECK_FALSE(any_part_file(dir.path));
    // not stopped: every frame is made once (twice for the GIF's two passes) and the file written
    std::atomic<bool> never{false};
    CountingFrames all(a, never, -1);
    anim::write_video(a, all, file.string(), &never);
    CHECK(all.made == (std::string(name).ends_with(".gif") ? 2 : 1) * a.frames.size());
    CHECK(probe(file, "nb_read_frames") == "31");
  }
}

// ffmpeg dying in the middle of the frames (a stand-in that reads 1 MB, then kills itself):
// the next write fails with EPIPE, not a SIGPIPE that would end this process (SIGPIPE at its
// default action here, as in blocksim), the error gives the signal, no file is left, and no
// SIGPIPE stays pending or blocked afterwards.
TEST_CASE("video: ffmpeg killed in the middle: its signal in the error, no file, SIGPIPE not fatal") {
  TempDir dir;
  const fs::path fake = dir.path / "dying-ffmpeg";
  {
    std::ofstream s(fake);
    s << "#!/bin/sh\nhead -c 1000000 > /dev/null\nkill -9 $$\n";
  }
  fs::permissions(fake, fs::perms::owner_all);
  struct sigaction old_action{}, dfl{};
  dfl.sa_handler = SIG_DFL;
  sigemptyset(&dfl.sa_mask);
  sigaction(SIGPIPE, &dfl, &old_action);
  const anim::Animation a = moving_marker(2.0, 15, 1, 320, 180);  // 31 frames of 230 KB
  const fs::path file = dir.path / "dies.mp4";
  {
    EnvVar env("BLOCKSIM_FFMPEG", fake.string());
    try {
      anim::write_video(a, file.string());
      FAIL("no error");
    } catch (const std::runtime_error& e) {
      const std::string msg = e.what();
      CHECK_MESSAGE(msg.find("ffmpeg failed (killed by signal 9)") != std::string::npos, msg);
      CHECK_MESSAGE(msg.find(file.string()) != std::string::npos, msg);
    }
  }
  CHECK_FALSE(fs::exists(file));
  CHECK_FALSE(any_part_file(dir.path));
  sigset_t pending, blocked;
  sigpending(&pending);
  CHECK(sigismember(&pending, SIGPIPE) == 0);
  pthread_sigmask(SIG_BLOCK, nullptr, &blocked);
  CHECK(sigismember(&blocked, SIGPIPE) == 0);
  sigaction(SIGPIPE, &old_action, nullptr);
}

// render() passes RenderOptions::stop to the writer: a flag set (as by a SIGINT handler) 0.3 s
// into a render of 3,000 frames (tens of seconds) stops it between frames: Interrupted, no
// file, for the video and for the page; and a flag set before render() stops it at once.
TEST_CASE("render: a stop flag set during the render stops it: Interrupted, no file") {
  TempDir dir;
  engine::Log log;
  log.columns = {"t", "X", "Y", "theta", "l1", "l2", "l3", "phi1", "phi2", "phi3"};
  for (int r = 0; r <= 10000; ++r) {
    const double t = r * 0.01;
    log.data.insert(log.data.end(), {t, std::sin(0.1 * t), std::cos(0.1 * t), 0.05 * t, 0.3, 0.3,
                                     0.3, 0.0, 0.0, 0.0});
  }
  engine::ExtraElement e;
  e.tag = "animation";
  e.attributes = {{"id", "long"}, {"kind", "cobot"}, {"fps", "30"}};
  const auto a = anim::resolve(anim::parse_animation(e), log.columns, nullptr);
  for (const char* name : {"long.mp4", "long.html"}) {
    const fs::path file = dir.path / name;
    std::atomic<bool> stop{false};
    anim::RenderOptions options;
    options.stop = &stop;
    std::thread interrupt([&] {
      std::this_thread::sleep_for(std::chrono::milliseconds(300));
      stop.store(true);
    });
    const auto t0 = std::chrono::steady_clock::now();
    bool interrupted = false;
    try {
      anim::render(a, log, file, options);
    } catch (const anim::Interrupted&) {
      interrupted = true;
    }
    interrupt.join();
    // the page takes less than 0.3 s: written, not interrupted
    if (std::string(name).ends_with(".mp4")) {
      CHECK(interrupted);
      CHECK(std::chrono::steady_clock::now() - t0 < std::chrono::seconds(20));
      CHECK_FALSE(fs::exists(file));
      CHECK_FALSE(any_part_file(dir.path));
    }
    std::atomic<bool> set{true};
    options.stop = &set;
    fs::remove(file);
    CHECK_THROWS_AS(anim::render(a, log, file, options), anim::Interrupted);
    CHECK_FALSE(fs::exists(file));
  }
}
