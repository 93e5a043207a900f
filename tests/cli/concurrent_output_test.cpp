// Two `blocksim run` processes with the same --out and --run-name at once, many times: each
// writes its own temporary files, both exit 0, and the CSV and JSON in place always belong to
// the same run — after both finished, and for a reader that reads them while the runs commit
// (holding a shared flock on the directory, engine/output/output.h). The runs differ only in x(0) = b,
// which is the CSV's first value of x and is named in the JSON's command, so a CSV of one run
// with the JSON of the other is seen; the JSON's csv_sha256 must be the CSV's.
// Fixture: tests/data/sweep/riccati.xml (x' = a x^2, x(0) = b), 100001 rows a run.

#include <doctest/doctest.h>
#include <fcntl.h>
#include <spawn.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "engine/infra/sha256.h"
#include "tests/support/run_diagram.h"
#include "tests/support/shell.h"

extern char** environ;

namespace fs = std::filesystem;

namespace {

pid_t spawn(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  REQUIRE(rc == 0);
  return pid;
}

// The b a run's JSON names ("--set b=0.5" in its command), or 0 when neither.
double json_b(const std::string& json) {
  if (json.find("--set b=0.25") != std::string::npos) return 0.25;
  if (json.find("--set b=0.5") != std::string::npos) return 0.5;
  return 0.0;
}

// x at t = 0 (the second field of the CSV's second line), or -1 when the CSV is malformed there.
double csv_b(const std::string& csv) {
  const auto l1 = csv.find('\n');
  if (l1 == std::string::npos || csv.compare(0, l1, "t,x,x_sq") != 0) return -1;
  const auto c1 = csv.find(',', l1);
  const auto c2 = csv.find(',', c1 + 1);
  if (c1 == std::string::npos || c2 == std::string::npos) return -1;
  try {
    return std::stod(csv.substr(c1 + 1, c2 - c1 - 1));
  } catch (const std::exception&) {
    return -1;
  }
}

// What is wrong with the pair (empty: they belong together).
std::string pair_problem(const std::string& csv, const std::string& json) {
  if (json.empty() || csv.empty()) return "";  // not both in place yet
  const double jb = json_b(json), cb = csv_b(csv);
  if (cb < 0) return "a malformed CSV";
  if (jb != cb)
    return "a CSV of b = " + std::to_string(cb) + " with the JSON of b = " + std::to_string(jb);
  const auto k = json.find("\"csv_sha256\": \"");
  if (k == std::string::npos) return "a JSON without csv_sha256";
  if (json.substr(k + 15, 64) != engine::sha256_hex(csv)) return "a JSON whose csv_sha256 is not the CSV's";
  return "";
}

}  // namespace

TEST_CASE("run: two runs of one name at once never mix their files, for a reader during the commits") {
  const fs::path dir = fs::temp_directory_path() /
                       ("blocksim_concurrent_run_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string riccati = tests::source_path("tests/data/sweep/riccati.xml");
  auto args = [&](const std::string& b) {
    return std::vector<std::string>{BLOCKSIM_EXE, "run", riccati, "--set", "b=" + b,
                                    "--t-end", "1", "--output-step", "1e-5", "--run-name",
                                    "same", "--out", dir.string(), "--quiet"};
  };
  const fs::path csv_path = dir / "same.csv", json_path = dir / "same.json";
  const int rounds = 12;
  int reads = 0;
  for (int round = 0; round < rounds; ++round) {
    const pid_t p1 = spawn(args("0.5"));
    const pid_t p2 = spawn(args("0.25"));
    int st1 = -1, st2 = -1;
    bool done1 = false, done2 = false;
    while (!done1 || !done2) {
      // A reader: under a shared lock on the directory, both files are one run's.
      const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
      REQUIRE(fd >= 0);
      ::flock(fd, LOCK_SH);
      const std::string json = tests::read_file(json_path);
      const std::string csv = tests::read_file(csv_path);
      ::close(fd);
      ++reads;
      const std::string bad = pair_problem(csv, json);
      INFO("round ", round, " while the runs commit");
      CHECK_MESSAGE(bad.empty(), "a reader saw " << bad);
      if (!done1) done1 = ::waitpid(p1, &st1, WNOHANG) == p1;
      if (!done2) done2 = ::waitpid(p2, &st2, WNOHANG) == p2;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    INFO("round ", round);
    CHECK((WIFEXITED(st1) && WEXITSTATUS(st1) == 0));
    CHECK((WIFEXITED(st2) && WEXITSTATUS(st2) == 0));
    const std::string csv = tests::read_file(csv_path);
    const std::string bad = pair_problem(csv, tests::read_file(json_path));
    CHECK_MESSAGE(bad.empty(), "after both runs: " << bad);
    long lines = 0;
    for (char c : csv) lines += c == '\n';
    CHECK(lines == 1 + 100001);
    for (const auto& e : fs::directory_iterator(dir))
      CHECK_MESSAGE(e.path().extension() != ".part", "left behind: " << e.path());
    fs::remove(csv_path);
    fs::remove(json_path);
  }
  CHECK(reads >= rounds);
  fs::remove_all(dir);
}
