#include "anim/video.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <pthread.h>

#include <atomic>
#include <bit>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "anim/raster.h"
#include "engine/infra/errors.h"
#include "engine/output/output.h"

extern char** environ;

namespace anim {

namespace fs = std::filesystem;

namespace {

// Cairo's ARGB32 pixels as ffmpeg names their memory order.
constexpr const char* kPixelFormat = std::endian::native == std::endian::little ? "bgra" : "argb";
constexpr std::size_t kMessageTail = 4000;  // characters of ffmpeg's messages kept in an error

void remove_quietly(const std::string& path) {
  std::error_code ec;
  fs::remove(path, ec);
}

std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// SIGPIPE blocked in this thread while frames are written to ffmpeg: a pipe whose reader died
// fails with EPIPE (reported with ffmpeg's own messages) instead of killing the process. A
// SIGPIPE raised meanwhile is taken off again before the old mask comes back.
class SigpipeBlocked {
 public:
  SigpipeBlocked() {
    sigemptyset(&pipe_);
    sigaddset(&pipe_, SIGPIPE);
    pthread_sigmask(SIG_BLOCK, &pipe_, &old_);
    sigset_t pending;
    sigpending(&pending);
    was_pending_ = sigismember(&pending, SIGPIPE) == 1;
  }
  ~SigpipeBlocked() {
    sigset_t pending;
    sigpending(&pending);
    if (!was_pending_ && sigismember(&pending, SIGPIPE) == 1) {
      const timespec zero{0, 0};
      while (sigtimedwait(&pipe_, nullptr, &zero) < 0 && errno == EINTR) {
      }
    }
    pthread_sigmask(SIG_SETMASK, &old_, nullptr);
  }
  SigpipeBlocked(const SigpipeBlocked&) = delete;
  SigpipeBlocked& operator=(const SigpipeBlocked&) = delete;

 private:
  sigset_t pipe_, old_;
  bool was_pending_ = false;
};

// An ffmpeg process reading frames on its standard input; its messages (stdout and stderr) go
// to a temporary file. The destructor of one not finished kills and reaps it.
class Ffmpeg {
 public:
  explicit Ffmpeg(std::vector<std::string> args) {
    program_ = ffmpeg_program();
    log_ = (fs::temp_directory_path() / "blocksim-ffmpeg-XXXXXX").string();
    const int log_fd = mkostemp(log_.data(), O_CLOEXEC);
    if (log_fd < 0)
      throw std::runtime_error("cannot create a temporary file for ffmpeg's messages: " +
                               std::string(std::strerror(errno)));
    int fds[2];
    if (pipe2(fds, O_CLOEXEC) != 0) {
      const int e = errno;
      close(log_fd);
      remove_quietly(log_);
      throw std::runtime_error("cannot create a pipe to ffmpeg: " + std::string(std::strerror(e)));
    }
    args.insert(args.begin(), program_);
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);

    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, fds[0], 0);  // dup2 clears O_CLOEXEC on fd 0
    posix_spawn_file_actions_adddup2(&actions, log_fd, 1);
    posix_spawn_file_actions_adddup2(&actions, log_fd, 2);
    // ffmpeg gets SIGPIPE as a fresh process has it: unblocked (this thread blocks it while
    // writing) and at its default action (a Python host ignores it).
    posix_spawnattr_t attr;
    posix_spawnattr_init(&attr);
    sigset_t mask, pipe_only;
    pthread_sigmask(SIG_BLOCK, nullptr, &mask);
    sigdelset(&mask, SIGPIPE);
    sigemptyset(&pipe_only);
    sigaddset(&pipe_only, SIGPIPE);
    posix_spawnattr_setsigmask(&attr, &mask);
    posix_spawnattr_setsigdefault(&attr, &pipe_only);
    posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
    const int rc = posix_spawnp(&pid_, program_.c_str(), &actions, &attr, argv.data(), environ);
    posix_spawnattr_destroy(&attr);
    posix_spawn_file_actions_destroy(&actions);
    close(fds[0]);
    close(log_fd);
    if (rc != 0) {
      close(fds[1]);
      remove_quietly(log_);
      pid_ = -1;
      if (rc == ENOENT)
        throw std::runtime_error("ffmpeg not found: install ffmpeg (Debian); looked for '" +
                                 program_ + "' on PATH, set BLOCKSIM_FFMPEG to use another program");
      throw std::runtime_error("cannot start '" + program_ + "': " + std::strerror(rc));
    }
    in_ = fds[1];
  }

  ~Ffmpeg() {
    if (in_ >= 0) close(in_);
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      int status = 0;
      while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
      }
    }
    remove_quietly(log_);
  }
  Ffmpeg(const Ffmpeg&) = delete;
  Ffmpeg& operator=(const Ffmpeg&) = delete;

  /// Writes n bytes to ffmpeg's input; false when ffmpeg stopped reading (it exited).
  bool write(const unsigned char* p, std::size_t n) {
    while (n > 0) {
      const ssize_t k = ::write(in_, p, n);
      if (k < 0) {
        if (errno == EINTR) continue;
        if (errno == EPIPE) return false;
        throw std::runtime_error("writing frames to ffmpeg failed: " +
                                 std::string(std::strerror(errno)));
      }
      p += k;
      n -= static_cast<std::size_t>(k);
    }
    return true;
  }

  /// Closes ffmpeg's input and waits for it; throws with its messages unless it succeeded.
  void finish() {
    close(in_);
    in_ = -1;
    int status = 0;
    while (waitpid(pid_, &status, 0) < 0) {
      if (errno != EINTR)
        throw std::runtime_error("waiting for ffmpeg failed: " + std::string(std::strerror(errno)));
    }
    pid_ = -1;
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return;
    std::string text = read_all(log_);
    if (text.size() > kMessageTail) text = "..." + text.substr(text.size() - kMessageTail);
    const std::string how = WIFEXITED(status)
                                ? "exit status " + std::to_string(WEXITSTATUS(status))
                                : "killed by signal " + std::to_string(WTERMSIG(status));
    throw std::runtime_error("ffmpeg failed (" + how + "):\n" +
                             (text.empty() ? std::string("(no message)") : text));
  }

 private:
  std::string program_, log_;
  pid_t pid_ = -1;
  int in_ = -1;
};

// ffmpeg's options for the frames on its standard input.
std::vector<std::string> input_options(const Animation& a) {
  return {"-hide_banner", "-nostats", "-loglevel", "error", "-y",
          "-f", "rawvideo", "-pix_fmt", kPixelFormat,
          "-video_size", std::to_string(a.width) + "x" + std::to_string(a.height),
          "-framerate", engine::format_double(a.fps), "-i", "-"};
}

// Makes, draws and pipes every frame, one at a time, to one ffmpeg process with `args`; throws
// when ffmpeg fails, Interrupted when `stop` is set (checked before each frame).
void pipe_frames(const Animation& a, FrameSource& frames, Raster& raster, const Projection& pr,
                 std::vector<std::string> args, const std::atomic<bool>* stop) {
  SigpipeBlocked no_sigpipe;
  Ffmpeg ff(std::move(args));
  const std::size_t bytes = static_cast<std::size_t>(a.width) * a.height * 4;
  Frame f;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    if (stop && stop->load()) throw Interrupted("animation '" + a.id + "' interrupted");
    frames.frame(k, f);
    raster.draw(a, f, pr);
    if (!ff.write(raster.data(), bytes)) break;  // ffmpeg exited: finish() says why
  }
  ff.finish();
}

// A temporary file name for the GIF's palette image.
std::string palette_path() {
  std::string p = (fs::temp_directory_path() / "blocksim-palette-XXXXXX.png").string();
  const int fd = mkostemps(p.data(), 4, O_CLOEXEC);
  if (fd < 0)
    throw std::runtime_error("cannot create a temporary file for the GIF's palette: " +
                             std::string(std::strerror(errno)));
  close(fd);
  return p;
}

bool ends_with(const std::string& s, const char* suffix) {
  const std::size_t n = std::strlen(suffix);
  if (s.size() < n) return false;
  for (std::size_t i = 0; i < n; ++i)
    if (std::tolower(static_cast<unsigned char>(s[s.size() - n + i])) != suffix[i]) return false;
  return true;
}

}  // namespace

std::string ffmpeg_program() {
  const char* env = std::getenv("BLOCKSIM_FFMPEG");
  return env && *env ? env : "ffmpeg";
}

void write_video(const Animation& a, const std::string& path) {
  StoredFrames frames(a.frames);
  write_video(a, frames, path);
}

void write_video(const Animation& a, FrameSource& frames, const std::string& path,
                 const std::atomic<bool>* stop) {
  const std::string what = "video '" + path + "'";
  const bool mp4 = ends_with(path, ".mp4"), gif = ends_with(path, ".gif");
  if (!mp4 && !gif)
    throw std::runtime_error(what + ": the format is taken from the file name, which must end in "
                             ".mp4 or .gif");
  if (frames.size() == 0) throw std::runtime_error(what + ": the animation has no frames");
  if (!std::isfinite(a.fps) || a.fps <= 0)
    throw std::runtime_error(what + ": fps must be a positive number, found " +
                             engine::format_double(a.fps));
  std::unique_ptr<Raster> raster;
  try {
    raster = std::make_unique<Raster>(a.width, a.height);
  } catch (const std::exception& e) {
    throw std::runtime_error(what + ": " + e.what());
  }
  const Projection pr = make_projection(a.view, a.width, a.height);
  raster->prepare_static(a, pr);

  const std::string part = engine::part_path(path);
  std::string palette;
  try {
    if (mp4) {
      std::vector<std::string> args = input_options(a);
      if (a.width % 2 || a.height % 2)
        args.insert(args.end(), {"-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2:color=white"});
      args.insert(args.end(), {"-an", "-c:v", "libx264", "-preset", "veryfast", "-crf", "20",
                               "-pix_fmt", "yuv420p", "-movflags", "+faststart", "-f", "mp4",
                               part});
      pipe_frames(a, frames, *raster, pr, std::move(args), stop);
    } else {
      palette = palette_path();
      std::vector<std::string> first = input_options(a);
      first.insert(first.end(), {"-vf", "palettegen", "-frames:v", "1", "-update", "1", "-f",
                                 "image2", "-c:v", "png", palette});
      pipe_frames(a, frames, *raster, pr, std::move(first), stop);
      std::vector<std::string> second = input_options(a);
      second.insert(second.end(), {"-i", palette, "-lavfi", "[0:v][1:v]paletteuse", "-loop", "0",
                                   "-f", "gif", part});
      pipe_frames(a, frames, *raster, pr, std::move(second), stop);
      remove_quietly(palette);
    }
    std::error_code ec;
    if (fs::file_size(part, ec) == 0 || ec)
      throw std::runtime_error("ffmpeg wrote no file '" + part + "'");
    fs::rename(part, path);
  } catch (const Interrupted&) {
    remove_quietly(part);
    if (!palette.empty()) remove_quietly(palette);
    throw;
  } catch (const std::exception& e) {
    remove_quietly(part);
    if (!palette.empty()) remove_quietly(palette);
    throw std::runtime_error(what + ": " + e.what());
  }
}

}  // namespace anim
