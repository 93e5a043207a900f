#include "engine/infra/file_read.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace engine {

namespace {

std::string quote(const std::string& path) { return "'" + path + "'"; }

std::string kind_of(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

[[noreturn]] void refuse(const std::string& path, std::string_view what, const std::string& why) {
  throw FileReadError(quote(path) + ": the " + std::string(what) + " is " + why);
}

[[noreturn]] void cannot(const std::string& verb, const std::string& path, std::string_view what,
                         int err) {
  throw FileReadError("cannot " + verb + " " + quote(path) + " (the " + std::string(what) +
                      "): " + std::strerror(err));
}

void check_mode(const std::string& path, std::string_view what, mode_t mode) {
  if (!S_ISREG(mode)) {
    const std::string k = kind_of(mode);
    refuse(path, what, k == "not a regular file" ? k : k + ", not a regular file");
  }
}

void check_size(const std::string& path, std::string_view what, std::uint64_t size,
                std::uint64_t max_bytes) {
  if (size > max_bytes)
    refuse(path, what,
           format_bytes(size) + " (" + std::to_string(size) + " bytes), more than the " +
               format_bytes(max_bytes) + " limit");
}

}  // namespace

std::string format_bytes(std::uint64_t bytes) {
  if (bytes < 1024) return std::to_string(bytes) + " bytes";
  const char* units[] = {"KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  double v = static_cast<double>(bytes);
  int u = -1;
  while (v >= 1024.0 && u < 5) {
    v /= 1024.0;
    ++u;
  }
  char buf[32];
  if (v == static_cast<double>(static_cast<std::uint64_t>(v)))
    std::snprintf(buf, sizeof buf, "%.0f %s", v, units[u]);
  else
    std::snprintf(buf, sizeof buf, "%.1f %s", v, units[u]);
  return buf;
}

std::uint64_t check_regular_file(const std::string& path, std::uint64_t max_bytes,
                                 std::string_view what) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) cannot("open", path, what, errno);
  check_mode(path, what, st.st_mode);
  const auto size = static_cast<std::uint64_t>(st.st_size);
  check_size(path, what, size, max_bytes);
  return size;
}

std::string read_regular_file(const std::string& path, std::uint64_t max_bytes,
                              std::string_view what) {
  // stat first: a FIFO or device is refused without being opened at all.
  check_regular_file(path, max_bytes, what);
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) cannot("open", path, what, errno);
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};  // what was opened may not be what was checked (replaced meanwhile)
  if (::fstat(fd, &st) != 0) cannot("read", path, what, errno);
  check_mode(path, what, st.st_mode);
  check_size(path, what, static_cast<std::uint64_t>(st.st_size), max_bytes);
  std::string text;
  text.reserve(static_cast<std::size_t>(st.st_size));
  char chunk[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, chunk, sizeof chunk);
    if (n < 0) {
      if (errno == EINTR) continue;
      cannot("read", path, what, errno);
    }
    if (n == 0) break;
    text.append(chunk, static_cast<std::size_t>(n));
    if (text.size() > max_bytes)  // grew while being read
      refuse(path, what, "larger than the " + format_bytes(max_bytes) + " limit (it grew while "
                         "being read)");
  }
  return text;
}

}  // namespace engine
