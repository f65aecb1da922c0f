// SPDX-License-Identifier: Apache-2.0
#pragma once
// Result of an operation that can fail at run time for reasons outside the program's control
// (a device, a file, the OS). Programmer errors use assert instead.
#include <string>
#include <utility>

namespace flyco::platform {

class [[nodiscard]] Status {
 public:
  static Status ok() { return Status{}; }
  static Status error(std::string message) { return Status{std::move(message)}; }

  bool is_ok() const noexcept { return !failed_; }
  explicit operator bool() const noexcept { return is_ok(); }
  const std::string& message() const noexcept { return message_; }

 private:
  Status() = default;
  explicit Status(std::string message) : failed_(true), message_(std::move(message)) {}

  bool failed_ = false;
  std::string message_;
};

}  // namespace flyco::platform
