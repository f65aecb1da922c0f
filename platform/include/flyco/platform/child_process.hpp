// SPDX-License-Identifier: Apache-2.0
#pragma once
// A child process started from an argument vector, never through a shell (a path with a quote
// in it stays a path): stdout and stderr to files, an optional working directory, a clean
// signal mask, a bounded wait, and SIGKILL when the owner goes before the child has ended.
// For the tools around the onboard stack (flyco-sim's plots, the benchmark drivers, the tests);
// nothing on the drone starts processes.
#include <sys/types.h>

#include <chrono>
#include <string>
#include <vector>

namespace flyco::platform {

struct ChildOutput {
  std::string out_path;  // stdout, truncated; required
  std::string err_path;  // stderr, truncated; empty: with stdout
};

class ChildProcess {
 public:
  // Starts `binary` (a bare name is looked up on PATH) with `args`, in `cwd` when one is given.
  ChildProcess(const std::string& binary, std::vector<std::string> args, const ChildOutput& output, const std::string& cwd = {});
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  bool spawned() const { return spawn_error_ == 0; }
  int spawn_error() const { return spawn_error_; }  // errno of a failed start, 0 otherwise
  pid_t pid() const { return pid_; }
  void signal(int sig) const;

  // The exit code; -1 when it was killed after `timeout`, ended by a signal, or never started.
  int wait(std::chrono::milliseconds timeout);

 private:
  pid_t pid_ = 0;
  int spawn_error_ = 0;
  bool reaped_ = false;
};

}  // namespace flyco::platform
