#pragma once
// The child processes of the report: each experiment's `blocksim run` and each figure's
// `blocksim draw`, run a few at a time.

#include <chrono>
#include <string>
#include <vector>

namespace report {

/// Seconds of the steady clock since `t0`.
inline double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// One `blocksim ...` child: its argv, the file its stdout and stderr go to, and how it ended.
struct Job {
  std::vector<std::string> argv;
  std::string log;
  int status = -1;  ///< exit status; 128 + signal when killed
  double seconds = 0.0;
};

/// Run every job, at most `parallel` at a time, each with stdin from /dev/null and stdout and
/// stderr to its log; returns when all have ended.
void run_jobs(std::vector<Job>& jobs, int parallel);

}  // namespace report
