// bad_corpus_runner: run one tests/bad/ case (format: tests/bad/README.md).
//
//   bad_corpus_runner --blocksim PATH --work DIR [--meta] CASE_FILE
//
// Runs PATH directly (fork + execve, no shell) in the case's directory, in its own process
// group, with the case's timeout (the whole group is killed on timeout) and, if the case says
// `interrupt: S`, a SIGINT (or the `signal:` given) to the group S seconds after the start,
// stdout and stderr captured to files in DIR; `mkdir:` directories are made and `before:`
// blocksim commands run (each must exit 0) first; with `concurrent: N`, N copies of the
// command run at once. {out} is DIR/out, emptied first; {gen} is
// DIR/<generator>_<N>.xml.
// Exit status 0 when the case holds, 1 when it does not (the report says why), 2 when the case
// file or the command line is broken.
//
// `before:` steps run blocksim (the same PATH) first, in the same directory, with `env:` and
// `before_env:`; their output goes to DIR/beforeK_{stdout,stderr}.txt.
//
// --meta inverts the verdict, for the runner's own tests (tests/bad/meta/): the case must fail,
// and every "# meta-expect: TEXT" comment's TEXT must occur in the failure report.

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/bad/bad_case.h"

extern char** environ;

namespace {

namespace fs = std::filesystem;
using badcorpus::Case;
using badcorpus::Outcome;

constexpr std::size_t kShownStderr = 4096;  // bytes of stderr a failure report shows

std::string read_file(const std::string& path, std::size_t limit = std::string::npos) {
  std::ifstream f(path, std::ios::binary);
  std::string s;
  if (!f) return s;
  if (limit == std::string::npos) {
    std::ostringstream ss;
    ss << f.rdbuf();
    return ss.str();
  }
  s.resize(limit);
  f.read(s.data(), static_cast<std::streamsize>(limit));
  s.resize(static_cast<std::size_t>(f.gcount()));
  return s;
}

std::string shell_quote(const std::string& a) {
  if (!a.empty() && a.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-./=:{},+@%") == std::string::npos)
    return a;
  std::string r = "'";
  for (char c : a) r += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return r + "'";
}

/// Environment of the child: ours, with the case's NAME=VALUE entries replacing or adding.
std::vector<std::string> child_env(const std::vector<std::string>& extra) {
  std::vector<std::string> env;
  for (char** e = environ; *e; ++e) {
    const std::string kv = *e;
    const std::string name = kv.substr(0, kv.find('='));
    bool overridden = false;
    for (const auto& x : extra) overridden = overridden || x.substr(0, x.find('=')) == name;
    if (!overridden) env.push_back(kv);
  }
  env.insert(env.end(), extra.begin(), extra.end());
  return env;
}

/// Run argv[0] with argv in `cwd`, stdout/stderr to files, killed (as a group) after `timeout`.
Outcome run_process(const std::vector<std::string>& argv, const std::vector<std::string>& env,
                    const std::string& cwd, double timeout, double interrupt, int sig,
                    const std::string& out_file,
                    const std::string& err_file,
                    const std::vector<std::pair<int, unsigned long long>>& rlimits = {}) {
  std::vector<char*> cargv, cenv;
  for (const auto& a : argv) cargv.push_back(const_cast<char*>(a.c_str()));
  cargv.push_back(nullptr);
  for (const auto& e : env) cenv.push_back(const_cast<char*>(e.c_str()));
  cenv.push_back(nullptr);

  const int ofd = ::open(out_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  const int efd = ::open(err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  const int nfd = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
  if (ofd < 0 || efd < 0 || nfd < 0) throw std::runtime_error("cannot open capture files in " + err_file);

  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    // Child: only async-signal-safe calls until execve.
    ::setpgid(0, 0);
    ::dup2(nfd, 0);
    ::dup2(ofd, 1);
    ::dup2(efd, 2);
    for (const auto& [resource, value] : rlimits) {
      // The soft limit; the hard one only where it is lower (raising it needs privileges).
      rlimit rl{};
      ::getrlimit(resource, &rl);
      rl.rlim_cur = static_cast<rlim_t>(value);
      if (rl.rlim_max != RLIM_INFINITY && rl.rlim_max < rl.rlim_cur) rl.rlim_max = rl.rlim_cur;
      if (::setrlimit(resource, &rl) != 0) {
        const char msg[] = "bad_corpus_runner: setrlimit failed (a hard limit below the case's rlimit:?)\n";
        (void)!::write(2, msg, sizeof msg - 1);
        ::_exit(127);
      }
    }
    if (::chdir(cwd.c_str()) != 0) {
      const char msg[] = "bad_corpus_runner: chdir to the case directory failed\n";
      (void)!::write(2, msg, sizeof msg - 1);
      ::_exit(127);
    }
    ::execve(cargv[0], cargv.data(), cenv.data());
    const char msg[] = "bad_corpus_runner: execve of the blocksim binary failed\n";
    (void)!::write(2, msg, sizeof msg - 1);
    ::_exit(127);
  }
  ::setpgid(pid, pid);  // also from the parent: no race with the kill below
  ::close(ofd);
  ::close(efd);
  ::close(nfd);

  Outcome o;
  int status = 0;
  const auto start = std::chrono::steady_clock::now();
  const auto deadline = start + std::chrono::duration<double>(timeout);
  const auto interrupt_at = start + std::chrono::duration<double>(interrupt);
  bool interrupted = interrupt <= 0.0;
  auto pause = std::chrono::milliseconds(1);
  for (;;) {
    const pid_t r = ::waitpid(pid, &status, WNOHANG);
    if (r == pid) break;
    if (r < 0 && errno != EINTR) throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
    if (!interrupted && std::chrono::steady_clock::now() >= interrupt_at) {
      ::kill(-pid, sig);  // SIGINT as Ctrl-C in a terminal: to the whole foreground group
      interrupted = true;
    }
    if (std::chrono::steady_clock::now() >= deadline) {
      o.timed_out = true;
      ::kill(-pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      break;
    }
    std::this_thread::sleep_for(pause);
    if (pause < std::chrono::milliseconds(20)) pause *= 2;
  }
  ::kill(-pid, SIGKILL);  // anything the child left running in its group
  if (WIFEXITED(status)) o.exit_status = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) o.signal = WTERMSIG(status);
  o.stdout_text = read_file(out_file, 1 << 20);
  o.stderr_text = read_file(err_file, 8 << 20);
  return o;
}

int usage() {
  std::cerr << "usage: bad_corpus_runner --blocksim PATH --work DIR [--meta] CASE_FILE\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string blocksim, work, case_file;
  bool meta = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--blocksim" && i + 1 < argc) blocksim = argv[++i];
    else if (a == "--work" && i + 1 < argc) work = argv[++i];
    else if (a == "--meta") meta = true;
    else if (!a.empty() && a[0] != '-' && case_file.empty()) case_file = a;
    else return usage();
  }
  if (blocksim.empty() || work.empty() || case_file.empty()) return usage();

  Case c;
  std::string text;
  try {
    case_file = fs::absolute(case_file).lexically_normal().string();
    text = read_file(case_file);
    if (text.empty()) throw std::runtime_error(case_file + ": empty or unreadable case file");
    c = badcorpus::parse_case(text, case_file);
  } catch (const std::exception& e) {
    std::cerr << "bad_corpus_runner: broken case: " << e.what() << "\n";
    return 2;
  }

  const fs::path wdir = fs::absolute(work);
  const std::string out = (wdir / "out").string();
  std::string gen;
  std::vector<std::string> args;
  std::vector<std::string> before_problems;
  Outcome o;
  std::vector<Outcome> copies;
  try {
    fs::remove_all(wdir);
    fs::create_directories(out);
    if (!c.gen_name.empty()) {
      gen = (wdir / (c.gen_name + "_" + std::to_string(c.gen_args.at(0)) + ".xml")).string();
      badcorpus::generate(c.gen_name, c.gen_args, gen);
    }
    args.push_back(fs::absolute(blocksim).string());
    if (!c.mat_plugin.empty()) {
      // A link of the binary and of its libblocksim.so in DIR/host/ (the engine looks for its
      // plugin beside itself; LD_LIBRARY_PATH=DIR/host makes the binary load that link), beside
      // a broken blocksim_mat.so: the first N bytes of the real one, or a FIFO.
      const fs::path real = fs::path(args[0]).parent_path() / badcorpus::kMatPluginName;
      const fs::path host = wdir / "host";
      fs::create_directories(host);
      const fs::path exe = host / fs::path(args[0]).filename();
      std::error_code ec;
      fs::create_hard_link(args[0], exe, ec);
      if (ec) fs::copy_file(args[0], exe);
      bool linked_library = false;
      for (const auto& f : fs::directory_iterator(fs::path(args[0]).parent_path())) {
        const std::string name = f.path().filename().string();
        if (name.rfind("libblocksim.so", 0) != 0) continue;
        std::error_code lec;
        fs::create_hard_link(fs::canonical(f.path()), host / name, lec);
        if (lec) fs::copy_file(fs::canonical(f.path()), host / name);
        linked_library = true;
      }
      if (linked_library) c.env.push_back("LD_LIBRARY_PATH=" + host.string());
      const fs::path plugin = host / badcorpus::kMatPluginName;
      if (c.mat_plugin == "fifo") {
        if (::mkfifo(plugin.c_str(), 0644) != 0)
          throw std::runtime_error("cannot make the FIFO " + plugin.string());
      } else {
        if (!fs::is_regular_file(real))
          throw std::runtime_error("mat_plugin: no " + real.string() +
                                   " to truncate (blocksim built without matio?)");
        std::string bytes = read_file(real.string(), static_cast<std::size_t>(c.mat_plugin_bytes));
        std::ofstream(plugin, std::ios::binary) << bytes;
      }
      args[0] = exe.string();
    }
    for (const auto& a : badcorpus::split_args(badcorpus::substitute(c.args, out, gen, c.dir)))
      args.push_back(a);
    for (const auto& a : c.extra_args) args.push_back(badcorpus::substitute(a, out, gen, c.dir));
    std::vector<std::string> env;
    for (const auto& e : c.env) env.push_back(badcorpus::substitute(e, out, gen, c.dir));
    for (const auto& d : c.mkdirs) fs::create_directories(badcorpus::substitute(d, out, gen, c.dir));
    // The environment of the `before:` steps: env:, each name given in before_env: replaced.
    std::vector<std::string> before_env;
    for (const auto& e : c.before_env) before_env.push_back(badcorpus::substitute(e, out, gen, c.dir));
    for (const auto& e : env) {
      bool replaced = false;
      for (const auto& b : before_env) replaced = replaced || b.substr(0, b.find('=')) == e.substr(0, e.find('='));
      if (!replaced) before_env.push_back(e);
    }
    // `before:` steps: each must exit 0, else the case fails before its command runs.
    for (std::size_t k = 0; k < c.before.size() && before_problems.empty(); ++k) {
      std::vector<std::string> bargs{args.front()};
      for (const auto& a : badcorpus::split_args(badcorpus::substitute(c.before[k], out, gen, c.dir)))
        bargs.push_back(a);
      const std::string tag = "before" + std::to_string(k + 1);
      const Outcome b = run_process(bargs, child_env(before_env), c.dir, c.timeout, 0.0, SIGINT,
                                    (wdir / (tag + "_stdout.txt")).string(),
                                    (wdir / (tag + "_stderr.txt")).string());
      if (b.timed_out || b.signal || b.exit_status != 0)
        before_problems.push_back(
            "before: step " + std::to_string(k + 1) + " (" + c.before[k] + ") " +
            (b.timed_out ? std::string("timed out")
                         : b.signal ? "was killed by signal " + std::to_string(b.signal)
                                    : "exited " + std::to_string(b.exit_status)) +
            ", not 0: " + b.stderr_text.substr(0, 400));
    }
    // `concurrent: N`: N - 1 more copies of the command at the same time, each on a thread of
    // this runner; each must end as `exit:` says.
    if (before_problems.empty()) copies.resize(static_cast<std::size_t>(c.concurrent - 1));
    std::vector<std::thread> threads;
    std::vector<std::string> copy_errors(copies.size());
    for (std::size_t k = 0; k < copies.size(); ++k)
      threads.emplace_back([&, k] {
        const std::string tag = "copy" + std::to_string(k + 2);
        try {
          copies[k] = run_process(args, child_env(env), c.dir, c.timeout, c.interrupt, c.signal,
                                  (wdir / (tag + "_stdout.txt")).string(),
                                  (wdir / (tag + "_stderr.txt")).string(), c.rlimits);
        } catch (const std::exception& e) {
          copy_errors[k] = e.what();
        }
      });
    std::string main_error;
    try {
      if (before_problems.empty())
        o = run_process(args, child_env(env), c.dir, c.timeout, c.interrupt, c.signal,
                        (wdir / "stdout.txt").string(), (wdir / "stderr.txt").string(), c.rlimits);
    } catch (const std::exception& e) {
      main_error = e.what();
    }
    for (auto& t : threads) t.join();
    if (!main_error.empty()) throw std::runtime_error(main_error);
    for (std::size_t k = 0; k < copies.size(); ++k)
      if (!copy_errors[k].empty()) throw std::runtime_error(copy_errors[k]);
  } catch (const std::exception& e) {
    std::cerr << "bad_corpus_runner: " << case_file << ": cannot run: " << e.what() << "\n";
    return 2;
  }

  // A failed `before:` step is the case's failure: its command did not run.
  auto problems = before_problems.empty() ? badcorpus::check(c, o, out, gen) : before_problems;
  // Each concurrent copy is held to the same checks (the file checks are shared: not repeated).
  for (std::size_t k = 0; k < copies.size(); ++k)
    for (const auto& p : badcorpus::check(c, copies[k], out, gen))
      if (std::find(problems.begin(), problems.end(), p) == problems.end())
        problems.push_back("concurrent: copy " + std::to_string(k + 2) + ": " + p);

  std::ostringstream report;
  std::string cmd;
  for (std::size_t i = 0; i < args.size(); ++i) cmd += (i ? " " : "") + shell_quote(i ? args[i] : "blocksim");
  report << "case:    " << case_file << "\n"
         << "command: (cd " << shell_quote(c.dir) << " && " << cmd << ")\n"
         << "binary:  " << args[0] << "\n";
  for (const auto& e : c.env) report << "env:     " << badcorpus::substitute(e, out, gen, c.dir) << "\n";
  report << "exit:    expected " << c.exit << ", got ";
  if (o.timed_out) report << "timeout after " << c.timeout << " s (process group killed)";
  else if (o.signal) report << "signal " << o.signal << " (" << strsignal(o.signal) << ")";
  else report << o.exit_status;
  report << "\n";
  for (const auto& p : problems) report << "FAILED:  " << p << "\n";
  const std::string& err = o.stderr_text;
  report << "stderr (" << err.size() << " bytes, " << badcorpus::count_lines(err) << " lines):\n"
         << err.substr(0, kShownStderr);
  if (err.size() > kShownStderr) report << "\n... (" << err.size() - kShownStderr << " more bytes)";
  if (!err.empty() && err.back() != '\n') report << "\n";
  report << "work dir: " << wdir.string() << " (stdout.txt, stderr.txt, out/)\n";

  if (meta) {
    // The runner's own tests: this case is wrong on purpose; prove the runner says so.
    std::vector<std::string> expects;
    std::istringstream in(text);
    std::string line;
    const std::string tag = "# meta-expect:";
    while (std::getline(in, line))
      if (line.rfind(tag, 0) == 0) {
        std::string v = line.substr(tag.size());
        v.erase(0, v.find_first_not_of(' '));
        expects.push_back(v);
      }
    const std::string r = report.str();
    bool ok = !problems.empty() && !expects.empty();
    for (const auto& x : expects)
      if (r.find(x) == std::string::npos) {
        ok = false;
        std::cout << "meta: expected the report to contain '" << x << "'\n";
      }
    std::cout << (ok ? "meta case failed as it must:\n" : "META CASE DID NOT FAIL AS EXPECTED:\n") << r;
    return ok ? 0 : 1;
  }
  if (problems.empty()) {
    std::cout << "ok: " << case_file << "\n";
    return 0;
  }
  std::cout << report.str();
  return 1;
}
