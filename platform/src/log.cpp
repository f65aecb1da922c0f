// SPDX-License-Identifier: Apache-2.0
#include "flyco/platform/log.hpp"

#include <cstring>

namespace flyco::platform {
namespace {

std::atomic<Logger*> g_logger{nullptr};

void format_record(LogRecord& r, std::int64_t t_ns, LogLevel level, std::string_view tag,
                   const char* format, va_list args) {
  r.t_ns = t_ns;
  r.level = level;
  const std::size_t n = tag.copy(r.tag, LogRecord::kTagSize - 1);
  r.tag[n] = '\0';
  const int len = std::vsnprintf(r.text, LogRecord::kTextSize, format, args);
  if (len >= static_cast<int>(LogRecord::kTextSize)) {
    std::memcpy(r.text + LogRecord::kTextSize - 4, "...", 4);
  }
}

void write_record(std::FILE* out, const LogRecord& r) {
  const std::int64_t s = r.t_ns / 1'000'000'000;
  const std::int64_t ms = (r.t_ns / 1'000'000) % 1000;
  std::fprintf(out, "[%6lld.%03lld] %-5s %-10s %s\n", static_cast<long long>(s),
               static_cast<long long>(ms), to_string(r.level).data(), r.tag, r.text);
}

}  // namespace

std::string_view to_string(LogLevel level) {
  switch (level) {
    case LogLevel::kDebug: return "debug";
    case LogLevel::kInfo: return "info";
    case LogLevel::kWarn: return "warn";
    case LogLevel::kError: return "error";
  }
  return "?";
}

bool parse_log_level(std::string_view text, LogLevel& out) {
  for (LogLevel l : {LogLevel::kDebug, LogLevel::kInfo, LogLevel::kWarn, LogLevel::kError}) {
    if (text == to_string(l)) {
      out = l;
      return true;
    }
  }
  return false;
}

Logger::Logger(const Clock& clock, std::size_t capacity_pow2)
    : clock_(clock), queue_(capacity_pow2) {}

void Logger::log(LogLevel level, std::string_view tag, const char* format, ...) noexcept {
  va_list args;
  va_start(args, format);
  vlog(level, tag, format, args);
  va_end(args);
}

void Logger::vlog(LogLevel level, std::string_view tag, const char* format, va_list args) noexcept {
  if (level < level_.load(std::memory_order_relaxed)) return;
  const std::int64_t t = clock_.now().count();
  const bool queued = queue_.try_push_with([&](LogRecord& r) {
    va_list copy;
    va_copy(copy, args);
    format_record(r, t, level, tag, format, copy);
    va_end(copy);
  });
  if (!queued) dropped_.fetch_add(1, std::memory_order_relaxed);
}

std::size_t Logger::drain(std::FILE* out) {
  std::size_t n = 0;
  while (queue_.try_pop_with([&](const LogRecord& r) { write_record(out, r); })) ++n;
  const std::uint64_t dropped = dropped_.load(std::memory_order_relaxed);
  if (dropped != dropped_reported_) {
    std::fprintf(out, "[log] %llu records dropped (queue full)\n",
                 static_cast<unsigned long long>(dropped - dropped_reported_));
    dropped_reported_ = dropped;
  }
  if (n > 0) std::fflush(out);
  return n;
}

void install_logger(Logger* logger) noexcept { g_logger.store(logger, std::memory_order_release); }
Logger* installed_logger() noexcept { return g_logger.load(std::memory_order_acquire); }

void log_message(LogLevel level, std::string_view tag, const char* format, ...) noexcept {
  va_list args;
  va_start(args, format);
  if (Logger* logger = installed_logger()) {
    logger->vlog(level, tag, format, args);
  } else {
    LogRecord r;
    format_record(r, 0, level, tag, format, args);
    write_record(stderr, r);
  }
  va_end(args);
}

}  // namespace flyco::platform

#include <thread>

namespace flyco::platform {

void run_log_writer(Logger& logger, const std::atomic<bool>& stop, std::FILE* out,
                    std::chrono::milliseconds interval) {
  while (!stop.load(std::memory_order_acquire)) {
    logger.drain(out);
    std::this_thread::sleep_for(interval);
  }
  logger.drain(out);
}

}  // namespace flyco::platform
