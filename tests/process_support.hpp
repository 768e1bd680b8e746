#pragma once
// Running the perilune binary from tests: synchronously (exit status) or in the background
// (pid, to signal it), and reading its peak RSS.
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <string>
#include <vector>

namespace perilune::testing {

struct ChildResult {
  int exit_status = -1;  // 128 + signal when killed
  long max_rss_kb = 0;
};

inline pid_t spawn(const std::vector<std::string>& args) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv;
    std::string bin = PERILUNE_BINARY;
    argv.push_back(bin.data());
    std::vector<std::string> copy = args;
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    freopen("/dev/null", "w", stdout);
    freopen("/dev/null", "w", stderr);
    execv(bin.c_str(), argv.data());
    _exit(127);
  }
  return pid;
}

inline ChildResult wait_child(pid_t pid) {
  int st = 0;
  rusage ru{};
  wait4(pid, &st, 0, &ru);
  ChildResult r;
  r.exit_status = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
  r.max_rss_kb = ru.ru_maxrss;
  return r;
}

inline ChildResult run_perilune(const std::vector<std::string>& args) { return wait_child(spawn(args)); }

}  // namespace perilune::testing
