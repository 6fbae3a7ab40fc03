#pragma once
// Running the real mdplab binary from a test: exit code, stdout and stderr.

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

extern char** environ;

namespace mdptest {

struct RunResult {
  int exit_code = -1;  ///< the exit status, or minus the signal that killed the process
  std::string out;
  std::string err;
};

/// Options for `run_mdplab`.
struct RunOptions {
  std::vector<std::string> env;  ///< NAME=VALUE entries added to (or replacing) the environment
  int interrupt_after_ms = -1;   ///< send SIGINT after this many milliseconds (-1: never)
};

/// Runs `mdplab args...` with stdin from /dev/null, capturing output through temporary files
/// (so a large output cannot dead-lock a pipe).
inline RunResult run_mdplab(const std::vector<std::string>& args, const RunOptions& options = {}) {
  static int counter = 0;
  const std::string base =
      "/tmp/mdplab-test-" + std::to_string(getpid()) + "-" + std::to_string(counter++);
  const std::string out_path = base + ".out", err_path = base + ".err";
  std::vector<std::string> argv_s{MDPLAB_EXE};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 1, out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, 2, err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  // The extra entries replace inherited ones of the same name (getenv would return the first).
  std::vector<std::string> env_s;
  for (char** e = environ; *e; ++e) {
    const std::string entry(*e);
    const std::string name = entry.substr(0, entry.find('='));
    bool replaced = false;
    for (const auto& x : options.env) replaced |= x.substr(0, x.find('=')) == name;
    if (!replaced) env_s.push_back(entry);
  }
  env_s.insert(env_s.end(), options.env.begin(), options.env.end());
  std::vector<char*> envp;
  for (auto& e : env_s) envp.push_back(e.data());
  envp.push_back(nullptr);
  pid_t pid = 0;
  RunResult r;
  if (posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), envp.data()) == 0) {
    int status = 0;
    if (options.interrupt_after_ms >= 0) {
      usleep(static_cast<useconds_t>(options.interrupt_after_ms) * 1000u);
      kill(pid, SIGINT);
    }
    waitpid(pid, &status, 0);
    // A death by signal is negative, so that it can never pass for an exit code (130 included).
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
  }
  posix_spawn_file_actions_destroy(&fa);
  auto slurp = [](const std::string& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
  };
  r.out = slurp(out_path);
  r.err = slurp(err_path);
  std::remove(out_path.c_str());
  std::remove(err_path.c_str());
  return r;
}

}  // namespace mdptest
