// bad_corpus_fake: a stand-in for blocksim in the runner's own tests (tests/bad/meta/): it does
// exactly what its arguments say, so each meta case breaks one rule of the corpus on purpose.
//
//   --say TEXT        write TEXT and a newline to stderr, each '_' as a space (case args
//                     are split on spaces)
//   --print TEXT      write TEXT and a newline to stdout, each '_' as a space
//   --lines N         write N numbered lines to stderr
//   --bytes N         write N bytes ('x', no newline) to stderr
//   --touch PATH      create an empty file PATH
//   --write PATH TEXT write TEXT to PATH, each '_' as a space and each %XX as the byte 0xXX
//   --sleep S         sleep S seconds (in a child process too, to test the group kill)
//   --abort           die by SIGABRT
//   --claim PATH      create PATH, or exit 3 at once if it exists (of two copies run at once,
//                     the second to get there fails)
//   --whoami          write the path of its own executable (/proc/self/exe) to stderr
//   --exit N          exit with status N (default 0), after everything else

#include <fcntl.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

int main(int argc, char** argv) {
  int code = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const char* v = i + 1 < argc ? argv[i + 1] : "";
    if (a == "--say") { std::string t = v; for (char& ch : t) if (ch == '_') ch = ' '; std::fprintf(stderr, "%s\n", t.c_str()); ++i; }
    else if (a == "--print") { std::string t = v; for (char& ch : t) if (ch == '_') ch = ' '; std::printf("%s\n", t.c_str()); ++i; }
    else if (a == "--lines") { for (int k = 0; k < std::atoi(v); ++k) std::fprintf(stderr, "line %d\n", k + 1); ++i; }
    else if (a == "--bytes") { for (long k = 0; k < std::atol(v); ++k) std::fputc('x', stderr); ++i; }
    else if (a == "--touch") { std::ofstream{v}; ++i; }
    else if (a == "--write" && i + 2 < argc) {
      std::string t;
      for (const char* p = argv[i + 2]; *p; ++p) {
        if (*p == '_') t += ' ';
        else if (*p == '%' && p[1] && p[2]) { t += static_cast<char>(std::strtol(std::string(p + 1, 2).c_str(), nullptr, 16)); p += 2; }
        else t += *p;
      }
      std::ofstream(v, std::ios::binary) << t;
      i += 2;
    }
    else if (a == "--sleep") { if (fork() == 0) { sleep(static_cast<unsigned>(std::atoi(v))); _exit(0); } sleep(static_cast<unsigned>(std::atoi(v))); ++i; }
    else if (a == "--claim") { const int fd = open(v, O_WRONLY | O_CREAT | O_EXCL, 0644); if (fd < 0) return 3; close(fd); ++i; }
    else if (a == "--abort") { std::fflush(stderr); std::abort(); }
    else if (a == "--whoami") { char p[4096]; const ssize_t n = readlink("/proc/self/exe", p, sizeof p - 1); std::fprintf(stderr, "%.*s\n", static_cast<int>(n > 0 ? n : 0), p); }
    else if (a == "--exit") { code = std::atoi(v); ++i; }
    else { std::fprintf(stderr, "bad_corpus_fake: unknown argument '%s'\n", a.c_str()); return 99; }
  }
  return code;
}
