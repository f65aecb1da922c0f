// SPDX-License-Identifier: Apache-2.0
// The onboard prediction client and flyco-ground as separate processes over Cyclone DDS on
// loopback, through the user-space 4G link emulator (5 Mbit/s up, 20 Mbit/s down, 80 ms RTT):
// a mesh comes back; with the link cut the client falls back to the onboard predictor and
// recovers when it returns; corrupt, truncated, oversized and stale requests are counted by
// the ground service, which keeps serving.
#include <gtest/gtest.h>

#include <regex>

#include "box_target.hpp"
#include "child_process.hpp"
#include "flyco/fakes/cellular_link.hpp"
#include "flyco/prediction/dds_prediction_link.hpp"
#include "flyco/prediction/geometric_predictor.hpp"
#include "flyco/prediction/ground_telemetry.hpp"
#include "flyco/prediction/prediction_client.hpp"
#include "flyco/prediction/request_builder.hpp"
#include "flyco/prediction/wire_codec.hpp"

namespace flyco {
namespace {

using namespace std::chrono_literals;

platform::Nanos now() { return std::chrono::duration_cast<platform::Nanos>(std::chrono::steady_clock::now().time_since_epoch()); }

// Steps the client every 50 ms until `done` or `limit` passes; true when done.
template <class Done>
bool run_until(prediction::PredictionClient& client, Done done, std::chrono::seconds limit) {
  const auto end = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < end) {
    client.step(now(), 0);
    if (done()) return true;
    std::this_thread::sleep_for(50ms);
  }
  return false;
}

std::uint64_t counter(const std::string& out, const std::string& name) {
  std::smatch m;
  if (!std::regex_search(out, m, std::regex(name + " (\\d+)"))) return ~0ULL;
  return std::stoull(m[1]);
}

TEST(PredictionLink, GroundAnswersOverTheEmulatedLinkFallsBackWhenCutAndRecovers) {
  constexpr std::uint32_t kDomain = 37;
  fakes::CellularLinkConfig link_config;
  link_config.domain_id = kDomain;
  fakes::CellularLinkEmulator emulator;
  ASSERT_TRUE(emulator.start(link_config).is_ok());

  test::Child ground(FLYCO_GROUND_BINARY, {"--domain", std::to_string(kDomain), "--index", "1", "--peer", emulator.peer_for_ground()});
  ASSERT_TRUE(ground.spawned());

  platform::dds::DdsLinkConfig dds;
  dds.domain_id = kDomain;
  dds.participant_index = 0;
  dds.peers = {emulator.peer_for_onboard()};
  std::unique_ptr<platform::dds::Participant> participant;
  ASSERT_TRUE(platform::dds::Participant::create(dds, participant).is_ok());
  std::unique_ptr<prediction::DdsPredictionLink> link;
  ASSERT_TRUE(prediction::DdsPredictionLink::create(*participant, link).is_ok());

  const test::BoxTarget box = test::one_sided_box(3000);
  prediction::RequestBuilder builder;
  prediction::GeometricPredictor onboard;
  // Deadlines for a debug build: this tests the mechanism; bench_prediction_link the latency.
  prediction::PredictionClientConfig config;
  config.fallback_period = 1s;
  config.response_timeout = 5s;
  config.timeouts_to_fallback = 1;
  prediction::PredictionClient client(config, *link, onboard, [&](std::uint64_t id, prediction::PredictionRequest& out) {
    return builder.build({box.seen, {}, box.observers, 0.0, nullptr, {}, id, now().count()}, out);
  });

  // Discovery through the emulator, then the first answer from the ground.
  auto from = [&](prediction::PredictionSource source, std::uint64_t after) {
    return [&client, source, after] {
      const auto p = client.latest();
      return p != nullptr && p->source == source && p->request_id > after;
    };
  };
  ASSERT_TRUE(run_until(client, from(prediction::PredictionSource::kGround, 0), 30s)) << ground.err();
  auto p = client.latest();
  EXPECT_GT(p->surface.triangles.size(), 100U);
  EXPECT_GT(p->surface.points.size(), 2048U);
  std::printf("first ground answer: request %llu, %.0f ms after it was built\n", static_cast<unsigned long long>(p->request_id),
              double(p->latency.count()) * 1e-6);

  // Discovery can outlast the first request's deadline (a loaded machine): that falls back
  // and back once before the first ground answer. The switches counted are those from here.
  const prediction::PredictionClientStats before_cut = client.stats();

  // Cut the link: the client falls back and keeps publishing from the onboard predictor.
  emulator.set_outage(true);
  ASSERT_TRUE(run_until(client, from(prediction::PredictionSource::kOnboard, 0), 30s));
  EXPECT_TRUE(client.stats().on_fallback);
  EXPECT_EQ(client.stats().switches_to_fallback - before_cut.switches_to_fallback, 1U);
  const std::uint64_t last_onboard = client.latest()->request_id;

  // Restore it: the ground answers again and the client switches back.
  emulator.set_outage(false);
  ASSERT_TRUE(run_until(client, from(prediction::PredictionSource::kGround, last_onboard), 30s)) << ground.err();
  EXPECT_FALSE(client.stats().on_fallback);
  EXPECT_EQ(client.stats().switches_to_ground - before_cut.switches_to_ground, 1U);
  EXPECT_GT(emulator.uplink_stats().dropped_outage + emulator.downlink_stats().dropped_outage, 0U);

  // Bad requests straight onto the request topic: garbage, a truncated request, an oversized
  // one, and a copy of an old one. The ground counts each and goes on serving.
  std::unique_ptr<platform::dds::PacketWriter> raw;
  ASSERT_TRUE(participant->make_writer(prediction::kRequestTopic, prediction::prediction_topic_options(), raw).is_ok());
  prediction::PredictionRequest old;
  ASSERT_TRUE(builder.build({box.seen, {}, box.observers, 0.0, nullptr, {}, 1, 0}, old).is_ok());
  std::vector<std::uint8_t> old_bytes;
  ASSERT_TRUE(prediction::encode_request(old, old_bytes).is_ok());
  const std::vector<std::uint8_t> garbage(300, 0xAB);
  const std::vector<std::uint8_t> truncated(old_bytes.begin(), old_bytes.begin() + std::ptrdiff_t(old_bytes.size() / 2));
  const std::vector<std::uint8_t> oversized(prediction::WireLimits::kMaxRequestBytes + 100, 0x5A);
  // Keep-last-1: one at a time, waiting for each to cross (the ground's counters say).
  for (const std::vector<std::uint8_t>* bad : std::initializer_list<const std::vector<std::uint8_t>*>{&garbage, &truncated, &oversized, &old_bytes}) {
    ASSERT_TRUE(raw->write(*bad, 0).is_ok());
    run_until(client, [] { return false; }, 2s);
  }
  const std::uint64_t answered_before = client.stats().responses_accepted;
  ASSERT_TRUE(run_until(client, [&] { return client.stats().responses_accepted > answered_before; }, 15s)) << "still serving";

  // Telemetry: good records and one malformed, best effort; the ground counts both kinds.
  std::unique_ptr<platform::dds::PacketWriter> telemetry;
  ASSERT_TRUE(participant->make_writer(prediction::kTelemetryTopic, prediction::telemetry_topic_options(), telemetry).is_ok());
  for (int i = 0; i < 20; ++i) {
    prediction::GroundTelemetry t;
    t.t_sample_ns = now().count();
    t.position = {float(i), 2.0F, 10.0F};
    t.battery = 0.8F;
    std::array<std::uint8_t, prediction::kTelemetryBytes> record{};
    prediction::encode_telemetry(t, record);
    if (i == 10) record[0] = 'X';
    ASSERT_TRUE(telemetry->write(record, now().count()).is_ok());
    run_until(client, [] { return false; }, std::chrono::seconds(0));
    std::this_thread::sleep_for(100ms);
  }
  std::this_thread::sleep_for(500ms);

  telemetry.reset();
  raw.reset();
  ground.signal(SIGTERM);
  ASSERT_EQ(ground.wait(20s), 0) << ground.err();
  const std::string out = ground.out();
  EXPECT_EQ(counter(out, "rejected_corrupt"), 3U) << out << ground.err();
  EXPECT_EQ(counter(out, "rejected_stale"), 1U) << out;
  EXPECT_GE(counter(out, "answered"), 3U) << out;
  EXPECT_NE(ground.err().find("request rejected"), std::string::npos) << "each rejection is logged";
  // Best effort: a few may be lost on the way, none is taken when malformed.
  EXPECT_GE(counter(out, "telemetry"), 15U) << out;
  EXPECT_EQ(counter(out, "telemetry_rejected"), 1U) << out;
  EXPECT_EQ(client.stats().rejected_corrupt, 0U);
  emulator.stop();
}

}  // namespace
}  // namespace flyco
