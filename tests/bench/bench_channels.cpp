// SPDX-License-Identifier: Apache-2.0
// Channel costs: publish and read on one thread, cross-thread latency (ping-pong, half the round
// trip) and SPSC throughput between two threads.
#include <benchmark/benchmark.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "flyco/platform/latest_value.hpp"
#include "flyco/platform/spsc_ring.hpp"

namespace {

using flyco::platform::LatestValue;
using flyco::platform::SpscRing;

// Half the measured round-trip time per iteration.
void report_one_way(benchmark::State& state, std::chrono::steady_clock::time_point start) {
  const double ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - start).count();
  state.counters["one_way_ns"] = ns / static_cast<double>(state.iterations()) / 2.0;
}

template <std::size_t Bytes>
struct Payload {
  std::uint64_t words[Bytes / 8];
};

template <std::size_t Bytes>
void BM_LatestValuePublish(benchmark::State& state) {
  LatestValue<Payload<Bytes>> channel;
  Payload<Bytes> p{};
  for (auto _ : state) {
    ++p.words[0];
    channel.publish(p);
    benchmark::ClobberMemory();
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * Bytes));
}
BENCHMARK(BM_LatestValuePublish<64>);
BENCHMARK(BM_LatestValuePublish<512>);

template <std::size_t Bytes>
void BM_LatestValueRead(benchmark::State& state) {
  LatestValue<Payload<Bytes>> channel;
  channel.publish(Payload<Bytes>{});
  Payload<Bytes> p{};
  for (auto _ : state) {
    benchmark::DoNotOptimize(channel.read(p));
    benchmark::ClobberMemory();
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * Bytes));
}
BENCHMARK(BM_LatestValueRead<64>);
BENCHMARK(BM_LatestValueRead<512>);

// A reader racing a writer that publishes back to back (the worst case for the sequence lock).
void BM_LatestValueReadUnderWrites(benchmark::State& state) {
  LatestValue<Payload<64>> channel;
  channel.publish(Payload<64>{});
  std::atomic<bool> done{false};
  std::thread writer([&] {
    Payload<64> p{};
    while (!done.load(std::memory_order_relaxed)) {
      ++p.words[0];
      channel.publish(p);
    }
  });
  Payload<64> p{};
  for (auto _ : state) benchmark::DoNotOptimize(channel.read(p));
  done = true;
  writer.join();
}
BENCHMARK(BM_LatestValueReadUnderWrites)->UseRealTime();

// One-way latency: thread A publishes n, thread B waits for version n and answers on a second
// channel; time per iteration is one round trip, reported as half of it.
void BM_LatestValueLatency(benchmark::State& state) {
  LatestValue<Payload<64>> ping, pong;
  std::atomic<bool> done{false};
  std::thread echo([&] {
    std::uint64_t seen = 0;
    Payload<64> p{};
    while (!done.load(std::memory_order_relaxed)) {
      std::uint64_t v = 0;
      if (ping.read(p, v) && v != seen) {
        seen = v;
        pong.publish(p);
      }
    }
  });
  Payload<64> p{};
  std::uint64_t n = 0;
  const auto start = std::chrono::steady_clock::now();
  for (auto _ : state) {
    ping.publish(p);
    ++n;
    std::uint64_t v = 0;
    while (!(pong.read(p, v) && v == n)) {
    }
  }
  done = true;
  echo.join();
  report_one_way(state, start);
}
BENCHMARK(BM_LatestValueLatency)->UseRealTime();

void BM_SpscPushPop(benchmark::State& state) {
  SpscRing<Payload<64>, 1024> ring;
  Payload<64> p{};
  for (auto _ : state) {
    ring.try_push(p);
    ring.try_pop(p);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_SpscPushPop);

void BM_SpscLatency(benchmark::State& state) {
  SpscRing<std::uint64_t, 1024> to_echo, from_echo;
  std::atomic<bool> done{false};
  std::thread echo([&] {
    std::uint64_t v = 0;
    while (!done.load(std::memory_order_relaxed)) {
      if (to_echo.try_pop(v)) {
        while (!from_echo.try_push(v)) {
        }
      }
    }
  });
  std::uint64_t n = 0;
  std::uint64_t back = 0;
  const auto start = std::chrono::steady_clock::now();
  for (auto _ : state) {
    while (!to_echo.try_push(++n)) {
    }
    while (!from_echo.try_pop(back)) {
    }
  }
  done = true;
  echo.join();
  report_one_way(state, start);
}
BENCHMARK(BM_SpscLatency)->UseRealTime();

// Items per second from a producer thread to the benchmark thread.
void BM_SpscThroughput(benchmark::State& state) {
  SpscRing<Payload<64>, 1024> ring;
  std::atomic<bool> done{false};
  std::thread producer([&] {
    Payload<64> p{};
    while (!done.load(std::memory_order_relaxed)) {
      if (ring.try_push(p)) ++p.words[0];
    }
  });
  Payload<64> p{};
  std::int64_t items = 0;
  for (auto _ : state) {
    while (!ring.try_pop(p)) {
    }
    ++items;
  }
  done = true;
  producer.join();
  state.SetItemsProcessed(items);
}
BENCHMARK(BM_SpscThroughput)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
