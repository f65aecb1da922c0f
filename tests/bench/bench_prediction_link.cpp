// SPDX-License-Identifier: Apache-2.0
// Round trip of a prediction request through the 4G link emulator (5 Mbit/s up, 20 Mbit/s
// down, 80 ms RTT, 5 ms jitter) to flyco-ground and back: from the client building the
// request to it accepting the response, including encoding, DDS, the emulated link both ways,
// the ground's prediction and decoding. The target is a 35 x 20 x 15 m block seen from one
// side. Run against a release build:
//
//   ./build/host-release/tests/bench/bench_prediction_link [--requests N]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <thread>

#include "box_target.hpp"
#include "child_process.hpp"
#include "flyco/fakes/cellular_link.hpp"
#include "flyco/prediction/dds_prediction_link.hpp"
#include "flyco/prediction/geometric_predictor.hpp"
#include "flyco/prediction/prediction_client.hpp"
#include "flyco/prediction/request_builder.hpp"

using namespace flyco;
using namespace std::chrono_literals;

namespace {
platform::Nanos now() { return std::chrono::duration_cast<platform::Nanos>(std::chrono::steady_clock::now().time_since_epoch()); }
}  // namespace

int main(int argc, char** argv) {
  int requests = 30;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--requests") == 0 && i + 1 < argc) requests = std::atoi(argv[++i]);
  }
  constexpr std::uint32_t kDomain = 41;
  fakes::CellularLinkConfig link_config;
  link_config.domain_id = kDomain;
  link_config.uplink = {5e6, 40, 5, 0, 256 * 1024};
  link_config.downlink = {20e6, 40, 5, 0, 256 * 1024};
  fakes::CellularLinkEmulator emulator;
  if (auto s = emulator.start(link_config); !s.is_ok()) {
    std::fprintf(stderr, "%s\n", s.message().c_str());
    return 1;
  }
  test::Child ground(FLYCO_GROUND_BINARY, {"--domain", std::to_string(kDomain), "--index", "1", "--peer", emulator.peer_for_ground()});
  platform::dds::DdsLinkConfig dds;
  dds.domain_id = kDomain;
  dds.participant_index = 0;
  dds.peers = {emulator.peer_for_onboard()};
  std::unique_ptr<platform::dds::Participant> participant;
  std::unique_ptr<prediction::DdsPredictionLink> link;
  if (!platform::dds::Participant::create(dds, participant).is_ok() || !prediction::DdsPredictionLink::create(*participant, link).is_ok()) {
    return 1;
  }
  // The box target stretched to 35 x 20 x 15 m.
  test::BoxTarget box = test::one_sided_box(8000);
  for (auto* set : {&box.seen, &box.observers}) {
    for (auto& p : *set) p = p.cwiseProduct(Eigen::Vector3f(1.75F, 1.67F, 1.5F));
  }
  prediction::RequestBuilder builder;
  prediction::GeometricPredictor onboard;
  prediction::PredictionClientConfig config;
  config.request_period = 0ms;  // the next request as soon as the last one is answered
  config.response_timeout = 3s;
  prediction::PredictionClient client(config, *link, onboard, [&](std::uint64_t id, prediction::PredictionRequest& out) {
    return builder.build({box.seen, {}, box.observers, 0.0, nullptr, {}, id, now().count()}, out);
  });
  // Discovery first: wait for the first answer, which is not timed.
  const auto discovery_end = std::chrono::steady_clock::now() + 30s;
  while (client.latest() == nullptr && std::chrono::steady_clock::now() < discovery_end) {
    client.step(now(), 0);
    std::this_thread::sleep_for(1ms);
  }
  if (client.latest() == nullptr) {
    std::fprintf(stderr, "no answer from flyco-ground within 30 s\n%s\n", ground.err().c_str());
    return 1;
  }
  std::vector<double> round_trip_ms;
  std::uint64_t last = client.latest()->request_id;
  const auto end = std::chrono::steady_clock::now() + 120s;
  while (int(round_trip_ms.size()) < requests && std::chrono::steady_clock::now() < end) {
    client.step(now(), 0);
    const auto p = client.latest();
    if (p->request_id != last && p->source == prediction::PredictionSource::kGround) {
      last = p->request_id;
      round_trip_ms.push_back(double(p->latency.count()) * 1e-6);
    }
    std::this_thread::sleep_for(1ms);  // polling granularity: adds up to 1 ms
  }
  std::sort(round_trip_ms.begin(), round_trip_ms.end());
  const auto q = [&](double f) { return round_trip_ms.empty() ? 0 : round_trip_ms[std::size_t(f * double(round_trip_ms.size() - 1))]; };
  const auto up = emulator.uplink_stats(), down = emulator.downlink_stats();
  std::printf("round trip over %zu requests: median %.0f ms, p10 %.0f, p90 %.0f, max %.0f (timeouts %llu)\n", round_trip_ms.size(),
              q(0.5), q(0.1), q(0.9), q(1.0), static_cast<unsigned long long>(client.stats().timeouts));
  std::printf("link: up %llu datagrams %.1f KB, down %llu datagrams %.1f KB\n", static_cast<unsigned long long>(up.delivered),
              double(up.delivered_bytes) / 1024, static_cast<unsigned long long>(down.delivered), double(down.delivered_bytes) / 1024);
  ground.signal(SIGTERM);
  ground.wait(10s);
  return round_trip_ms.empty() ? 1 : 0;
}
