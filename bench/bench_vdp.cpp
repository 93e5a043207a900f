// Whole-process benchmark: `blocksim run diagrams/demo/van_der_pol.xml` against a
// hand-written CVODE program that integrates the same system with the same settings and
// writes the same CSV.
//
// System: Van der Pol, mu = 1,  x' = v,  v' = mu (1 - x^2) v - x,  x(0) = 2, v(0) = 0,
// t in [0, 1000], CVODE BDF with Newton and the dense linear solver, rtol 1e-6, atol 1e-10
// (the diagram's), one row every 0.01 s: 100,001 rows of t,x,v.
//
//   bench_vdp --handwritten OUT.csv     the hand-written program alone
//   bench_vdp [--runs N] [--blocksim PATH]
//       runs both in turn (hand-written, blocksim, hand-written, ...; N pairs after one warm-up
//       pair), each as a child process, and reads its CPU time (user + sys) from wait4; prints
//       both medians, how the two CSVs compare, and last:
//   blocksim/handwritten CPU ratio (median of N pairs): X

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <cvode/cvode.h>
#include <cvode/cvode_ls.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

namespace {

constexpr double kMu = 1.0, kTEnd = 1000.0, kStep = 0.01, kRtol = 1e-6, kAtol = 1e-10;

int vdp_rhs(double, N_Vector y, N_Vector ydot, void*) {
  const double* u = N_VGetArrayPointer(y);
  double* f = N_VGetArrayPointer(ydot);
  f[0] = u[1];                                   // x' = v
  f[1] = kMu * (1.0 - u[0] * u[0]) * u[1] - u[0];  // v' = mu (1 - x^2) v - x
  return 0;
}

void put(std::string& s, double v) {
  char buf[32];
  s.append(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
}

// The hand-written program: CVODE to each output time, rows into one buffer, one write.
int handwritten(const char* out) {
  SUNContext ctx;
  if (SUNContext_Create(nullptr, &ctx) != 0) return 1;
  N_Vector y = N_VNew_Serial(2, ctx);
  N_VGetArrayPointer(y)[0] = 2.0;
  N_VGetArrayPointer(y)[1] = 0.0;
  void* mem = CVodeCreate(CV_BDF, ctx);
  SUNMatrix A = SUNDenseMatrix(2, 2, ctx);
  SUNLinearSolver LS = SUNLinSol_Dense(y, A, ctx);
  if (CVodeInit(mem, vdp_rhs, 0.0, y) || CVodeSStolerances(mem, kRtol, kAtol) ||
      CVodeSetLinearSolver(mem, LS, A) || CVodeSetMaxNumSteps(mem, 1000000) ||
      CVodeSetStopTime(mem, kTEnd))
    return 1;
  const long rows = std::lround(kTEnd / kStep) + 1;
  std::string s;
  s.reserve(static_cast<std::size_t>(rows) * 3 * 25 + 16);
  s += "t,x,v\n";
  const double* u = N_VGetArrayPointer(y);
  for (long k = 0; k < rows; ++k) {
    const double tout = static_cast<double>(k) * kStep;
    if (k > 0) {
      double t = 0;
      if (CVode(mem, tout, y, &t, CV_NORMAL) < 0) return 1;
    }
    put(s, tout);
    s += ',';
    put(s, u[0]);
    s += ',';
    put(s, u[1]);
    s += '\n';
  }
  std::FILE* f = std::fopen(out, "wb");
  if (!f || std::fwrite(s.data(), 1, s.size(), f) != s.size() || std::fclose(f) != 0) return 1;
  SUNLinSolFree(LS);
  SUNMatDestroy(A);
  CVodeFree(&mem);
  N_VDestroy(y);
  SUNContext_Free(&ctx);
  return 0;
}

// CPU seconds (user + sys) of one child running argv; exits on a failed run.
double run_child(const std::vector<std::string>& args) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    std::freopen("/dev/null", "w", stdout);
    execv(argv[0], argv.data());
    std::_Exit(127);
  }
  int status = 0;
  rusage ru{};
  wait4(pid, &status, 0, &ru);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::fprintf(stderr, "bench_vdp: '%s' failed (status %d)\n", args[0].c_str(), status);
    std::exit(1);
  }
  const auto sec = [](const timeval& tv) { return tv.tv_sec + 1e-6 * tv.tv_usec; };
  return sec(ru.ru_utime) + sec(ru.ru_stime);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::vector<std::vector<double>> read_csv(const std::string& path, std::string& header) {
  std::ifstream f(path);
  std::getline(f, header);
  std::vector<std::vector<double>> rows;
  std::string line;
  while (std::getline(f, line)) {
    std::vector<double> r;
    std::istringstream ls(line);
    std::string cell;
    while (std::getline(ls, cell, ',')) r.push_back(std::strtod(cell.c_str(), nullptr));
    rows.push_back(std::move(r));
  }
  return rows;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 3 && std::strcmp(argv[1], "--handwritten") == 0) return handwritten(argv[2]);
  int runs = 5;
  std::string blocksim = BLOCKSIM_BINARY_DIR "/blocksim";
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--runs") == 0) runs = std::max(1, std::atoi(argv[i + 1]));
    if (std::strcmp(argv[i], "--blocksim") == 0) blocksim = argv[i + 1];
  }
  char dir_template[] = "/tmp/bench_vdp.XXXXXX";
  const std::string dir = mkdtemp(dir_template);
  const std::string self = "/proc/self/exe";
  char exe[4096];
  const ssize_t n = readlink(self.c_str(), exe, sizeof exe - 1);
  if (n <= 0) return 1;
  exe[n] = '\0';
  const std::vector<std::string> hand = {exe, "--handwritten", dir + "/hand.csv"};
  const std::vector<std::string> eng = {blocksim,      "run",      BLOCKSIM_SOURCE_DIR
                                        "/diagrams/demo/van_der_pol.xml",
                                        "--t-end",     "1000",     "--rtol",
                                        "1e-6",        "--out",    dir,
                                        "--quiet"};
  run_child(hand);  // warm-up pair
  run_child(eng);
  std::vector<double> th, te, ratio;
  for (int r = 0; r < runs; ++r) {
    th.push_back(run_child(hand));
    te.push_back(run_child(eng));
    ratio.push_back(te.back() / th.back());
  }
  std::string hh, he;
  const auto a = read_csv(dir + "/hand.csv", hh), b = read_csv(dir + "/van_der_pol.csv", he);
  double diff = 0;
  bool same_t = a.size() == b.size();
  for (std::size_t i = 0; same_t && i < a.size(); ++i) {
    same_t = a[i].size() == 3 && b[i].size() == 3 &&
             std::abs(a[i][0] - b[i][0]) <= 1e-12 * std::max(1.0, std::abs(b[i][0]));
    for (std::size_t c = 1; same_t && c < 3; ++c)
      diff = std::max(diff, std::abs(a[i][c] - b[i][c]));
  }
  std::printf("Van der Pol mu = 1, t in [0, %g], rtol %g, atol %g, %zu rows (header '%s' / '%s')\n",
              kTEnd, kRtol, kAtol, b.size(), hh.c_str(), he.c_str());
  std::printf("CSV: same times %s, max |x, v (blocksim) - x, v (hand-written)| = %.3g\n",
              same_t ? "yes" : "NO", diff);
  std::printf("CPU (user + sys), median of %d: hand-written %.3f s, blocksim %.3f s\n", runs,
              median(th), median(te));
  std::printf("blocksim/handwritten CPU ratio (median of %d pairs): %.3f\n", runs, median(ratio));
  for (const char* f : {"/hand.csv", "/van_der_pol.csv", "/van_der_pol.json"})
    std::remove((dir + f).c_str());
  rmdir(dir.c_str());
  return same_t ? 0 : 1;
}
