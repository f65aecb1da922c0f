// SPDX-License-Identifier: Apache-2.0
#pragma once
// A child process for tests that run the built binaries (platform::ChildProcess), its stdout
// and stderr captured to files the test reads.
#include <unistd.h>

#include <chrono>
#include <csignal>  // the signals Child::signal sends
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "flyco/platform/child_process.hpp"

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

// A child process with stdout and stderr captured to temporary files (removed with it), or both
// into a kept log.
class Child {
 public:
  Child(const std::string& binary, std::vector<std::string> args)
      : out_path_(temp_path("out")), err_path_(temp_path("err")), process_(binary, std::move(args), {out_path_, err_path_}) {}
  // Both streams into `log`, which is kept; the child runs in `cwd` when one is given (the
  // benchmarks' drivers: a mission's log, gnuplot in its plots folder).
  Child(const std::string& binary, std::vector<std::string> args, const std::string& log, const std::string& cwd = {})
      : out_path_(log), keep_output_(true), process_(binary, std::move(args), {out_path_, {}}, cwd) {}

  ~Child() {
    process_.wait(0ms);  // kills it if it still runs, before its files go
    if (!keep_output_) {
      std::remove(out_path_.c_str());
      std::remove(err_path_.c_str());
    }
  }

  bool spawned() const { return process_.spawned(); }
  pid_t pid() const { return process_.pid(); }
  void signal(int sig) const { process_.signal(sig); }

  // Exit code, or -1 if it had to be killed after `timeout`.
  int wait(std::chrono::milliseconds timeout = 30s) { return process_.wait(timeout); }

  std::string out() const { return read_file(out_path_); }
  std::string err() const { return read_file(err_path_); }

 private:
  std::string out_path_, err_path_;
  bool keep_output_ = false;
  platform::ChildProcess process_;
};

}  // namespace flyco::test
