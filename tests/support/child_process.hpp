// SPDX-License-Identifier: Apache-2.0
#pragma once
// A child process for tests that run the built binaries: stdout and stderr captured to files,
// a clean signal mask, a bounded wait, and SIGKILL if the test ends first.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace flyco::test {

using namespace std::chrono_literals;

inline std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline std::string temp_path(const char* stem) {
  return std::string("/tmp/flyco-test-") + stem + "-" + std::to_string(getpid()) + "-" +
         std::to_string(std::chrono::steady_clock::now().time_since_epoch().count());
}

// A child process with stdout and stderr captured to files.
class Child {
 public:
  Child(const std::string& binary, std::vector<std::string> args) : out_path_(temp_path("out")), err_path_(temp_path("err")) {
    start(binary, std::move(args), {});
  }
  // Both streams into `log`, which is kept; the child runs in `cwd` when one is given (the
  // benchmarks' drivers: a mission's log, gnuplot in its plots folder).
  Child(const std::string& binary, std::vector<std::string> args, const std::string& log, const std::string& cwd = {})
      : out_path_(log), keep_output_(true) {
    start(binary, std::move(args), cwd);
  }

  ~Child() {
    if (spawned_ && !reaped_) {
      kill(pid_, SIGKILL);
      wait();
    }
    if (!keep_output_) {
      std::remove(out_path_.c_str());
      std::remove(err_path_.c_str());
    }
  }

  bool spawned() const { return spawned_; }
  pid_t pid() const { return pid_; }
  void signal(int sig) const { kill(pid_, sig); }

  // Exit code, or -1 if it had to be killed after `timeout`.
  int wait(std::chrono::milliseconds timeout = 30s) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    int status = 0;
    while (waitpid(pid_, &status, WNOHANG) == 0) {
      if (std::chrono::steady_clock::now() > end) {
        kill(pid_, SIGKILL);
        waitpid(pid_, &status, 0);
        reaped_ = true;
        return -1;
      }
      std::this_thread::sleep_for(10ms);
    }
    reaped_ = true;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

  std::string out() const { return read_file(out_path_); }
  std::string err() const { return read_file(err_path_); }

 private:
  void start(const std::string& binary, std::vector<std::string> args, const std::string& cwd) {
    args.insert(args.begin(), binary);
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, out_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    if (err_path_.empty()) {
      posix_spawn_file_actions_adddup2(&actions, 1, 2);
    } else {
      posix_spawn_file_actions_addopen(&actions, 2, err_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    }
    if (!cwd.empty()) posix_spawn_file_actions_addchdir_np(&actions, cwd.c_str());
    // The test runner may have signals blocked; the child starts with a clean mask.
    posix_spawnattr_t attr;
    posix_spawnattr_init(&attr);
    sigset_t empty;
    sigemptyset(&empty);
    posix_spawnattr_setsigmask(&attr, &empty);
    posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK);
    // posix_spawnp: a bare name (gnuplot) is looked up on PATH; a path is used as it is.
    spawned_ = posix_spawnp(&pid_, argv[0], &actions, &attr, argv.data(), environ) == 0;
    posix_spawn_file_actions_destroy(&actions);
    posix_spawnattr_destroy(&attr);
  }

  std::string out_path_, err_path_;
  bool keep_output_ = false;
  pid_t pid_ = 0;
  bool spawned_ = false;
  bool reaped_ = false;
};

}  // namespace flyco::test
