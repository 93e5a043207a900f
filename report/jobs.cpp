#include "report/jobs.h"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <map>
#include <stdexcept>

namespace report {
namespace {

using Clock = std::chrono::steady_clock;

pid_t start(const Job& j) {
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("report: fork failed");
  if (pid == 0) {
    const int fd = ::open(j.log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int null = ::open("/dev/null", O_RDONLY);
    if (fd >= 0) {
      ::dup2(fd, 1);
      ::dup2(fd, 2);
    }
    if (null >= 0) ::dup2(null, 0);
    std::vector<char*> args;
    for (const auto& a : j.argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    ::execv(args[0], args.data());
    std::fprintf(stderr, "report: cannot execute %s\n", args[0]);
    ::_exit(127);
  }
  return pid;
}

}  // namespace

void run_jobs(std::vector<Job>& jobs, int parallel) {
  std::map<pid_t, std::pair<std::size_t, Clock::time_point>> running;
  std::size_t next = 0;
  while (next < jobs.size() || !running.empty()) {
    while (next < jobs.size() && static_cast<int>(running.size()) < parallel) {
      running[start(jobs[next])] = {next, Clock::now()};
      ++next;
    }
    int st = 0;
    const pid_t pid = ::waitpid(-1, &st, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      break;
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    Job& j = jobs[it->second.first];
    j.seconds = seconds_since(it->second.second);
    j.status = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + (WIFSIGNALED(st) ? WTERMSIG(st) : 0);
    running.erase(it);
  }
}

}  // namespace report
