// SPDX-License-Identifier: Apache-2.0
#pragma once
// Logging that a real-time thread can call: the caller formats into a fixed-size record in a
// preallocated lock-free queue and returns; a low-priority writer thread drains the queue to
// stderr. When the queue is full the record is dropped and counted, never waited for.
//
//   FLYCO_LOG_INFO("health", "loop %s overran %u times", name, n);
//
// Formatting uses vsnprintf into the record, which does not allocate for the conversions we use
// (%d %u %s %f %g %x and their length modifiers).
#include <atomic>
#include <cstdarg>
#include <cstdint>
#include <cstdio>
#include <string_view>

#include "flyco/platform/bounded_mpsc_queue.hpp"
#include "flyco/platform/clock.hpp"

namespace flyco::platform {

enum class LogLevel : std::uint8_t { kDebug, kInfo, kWarn, kError };

std::string_view to_string(LogLevel level);
// Parses "debug" | "info" | "warn" | "error"; false if unknown.
bool parse_log_level(std::string_view text, LogLevel& out);

struct LogRecord {
  static constexpr std::size_t kTagSize = 16;
  static constexpr std::size_t kTextSize = 224;
  std::int64_t t_ns = 0;  // stack clock time when logged (simulated time in simulation)
  LogLevel level = LogLevel::kInfo;
  char tag[kTagSize] = {};
  char text[kTextSize] = {};  // truncated with "..." when longer
};

class Logger {
 public:
  // Allocates the queue; `capacity_pow2` records.
  Logger(const Clock& clock, std::size_t capacity_pow2 = 4096);

  void set_level(LogLevel level) noexcept { level_.store(level, std::memory_order_relaxed); }
  LogLevel level() const noexcept { return level_.load(std::memory_order_relaxed); }

  // Any thread, including real-time ones: never blocks, locks or allocates.
  void log(LogLevel level, std::string_view tag, const char* format, ...) noexcept
      __attribute__((format(printf, 4, 5)));
  void vlog(LogLevel level, std::string_view tag, const char* format, va_list args) noexcept;

  // Writer thread only: writes every queued record to `out`; returns how many.
  std::size_t drain(std::FILE* out);

  std::uint64_t dropped() const noexcept { return dropped_.load(std::memory_order_relaxed); }

 private:
  const Clock& clock_;
  std::atomic<LogLevel> level_{LogLevel::kInfo};
  BoundedMpscQueue<LogRecord> queue_;
  std::atomic<std::uint64_t> dropped_{0};
  std::uint64_t dropped_reported_ = 0;  // writer only
};

// The process-wide logger used by the macros. Until one is installed (early boot, tools, tests)
// records go straight to stderr.
void install_logger(Logger* logger) noexcept;
Logger* installed_logger() noexcept;
void log_message(LogLevel level, std::string_view tag, const char* format, ...) noexcept
    __attribute__((format(printf, 3, 4)));

}  // namespace flyco::platform

#define FLYCO_LOG_DEBUG(tag, ...) \
  ::flyco::platform::log_message(::flyco::platform::LogLevel::kDebug, tag, __VA_ARGS__)
#define FLYCO_LOG_INFO(tag, ...) \
  ::flyco::platform::log_message(::flyco::platform::LogLevel::kInfo, tag, __VA_ARGS__)
#define FLYCO_LOG_WARN(tag, ...) \
  ::flyco::platform::log_message(::flyco::platform::LogLevel::kWarn, tag, __VA_ARGS__)
#define FLYCO_LOG_ERROR(tag, ...) \
  ::flyco::platform::log_message(::flyco::platform::LogLevel::kError, tag, __VA_ARGS__)

namespace flyco::platform {

// Lets one record through per `interval` and counts the ones it held back, for errors that can
// repeat thousands of times a second (a stream of malformed packets). Single thread.
class LogThrottle {
 public:
  explicit LogThrottle(Nanos interval) : interval_(interval) {}
  // True when a record may be written now; `suppressed` then says how many were held back
  // since the last one that went through.
  bool allow(Nanos now, std::uint64_t& suppressed) noexcept {
    if (have_last_ && now - last_ < interval_) {
      ++held_back_;
      return false;
    }
    have_last_ = true;
    last_ = now;
    suppressed = held_back_;
    held_back_ = 0;
    return true;
  }

 private:
  Nanos interval_;
  Nanos last_{0};
  bool have_last_ = false;
  std::uint64_t held_back_ = 0;
};

// Body of the log writer thread: drains `logger` to `out` every `interval` of real time until
// `stop`, then once more. Runs at SCHED_OTHER; it is the only consumer of the queue.
void run_log_writer(Logger& logger, const std::atomic<bool>& stop, std::FILE* out,
                    std::chrono::milliseconds interval);
}  // namespace flyco::platform
