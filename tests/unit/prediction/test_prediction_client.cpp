// SPDX-License-Identifier: Apache-2.0
// The onboard prediction client against an in-memory link and ground: the answer to the
// request in flight is published in the world frame; corrupt, stale and mismatched responses
// change nothing; missed deadlines or a refusing link switch to the onboard predictor, and a
// good response switches back.
#include <gtest/gtest.h>

#include <deque>

#include "box_target.hpp"
#include "flyco/prediction/geometric_predictor.hpp"
#include "flyco/prediction/prediction_client.hpp"
#include "flyco/prediction/request_builder.hpp"
#include "flyco/prediction/wire_codec.hpp"

namespace flyco::prediction {
namespace {

using namespace std::chrono_literals;

// Requests go into `sent`; responses come from `inbox`. `answering` makes a ground answer
// every request at once with the real predictor.
class FakeLink final : public PredictionLink {
 public:
  platform::Status send_request(std::span<const std::uint8_t> message) override {
    if (refuse) return platform::Status::error("link down");
    sent.emplace_back(message.begin(), message.end());
    if (answering) answer(sent.back());
    return platform::Status::ok();
  }
  bool receive_response(std::vector<std::uint8_t>& out, std::chrono::milliseconds) override {
    if (inbox.empty()) return false;
    out = inbox.front();
    inbox.pop_front();
    return true;
  }

  void answer(const std::vector<std::uint8_t>& request_bytes) {
    PredictionRequest request;
    ASSERT_TRUE(decode_request(request_bytes, request).is_ok());
    PredictionResponse response;
    response.request_id = request.request_id;
    response.normalisation = request.normalisation;
    response.predictor = "geometric";
    ASSERT_TRUE(ground.predict(request, response.surface).is_ok());
    std::vector<std::uint8_t> bytes;
    ASSERT_TRUE(encode_response(response, bytes).is_ok());
    inbox.push_back(bytes);
  }

  bool answering = true, refuse = false;
  std::vector<std::vector<std::uint8_t>> sent;
  std::deque<std::vector<std::uint8_t>> inbox;
  GeometricPredictor ground;
};

// One request built from the box target, handed out again with each new id.
class ClientTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const test::BoxTarget box = test::one_sided_box(2500);
    RequestBuilder builder;
    ASSERT_TRUE(builder.build({box.seen, {}, box.observers, 0.0, nullptr, {}, 1, 0}, prototype_).is_ok());
  }
  PredictionClient make_client(FakeLink& link) {
    PredictionClientConfig c;
    c.fallback_period = 1s;
    return PredictionClient(c, link, onboard_, [this](std::uint64_t id, PredictionRequest& out) {
      out = prototype_;
      out.request_id = id;
      return platform::Status::ok();
    });
  }
  static platform::Nanos at(double seconds) { return std::chrono::duration_cast<platform::Nanos>(std::chrono::duration<double>(seconds)); }

  PredictionRequest prototype_;
  GeometricPredictor onboard_;
};

TEST_F(ClientTest, PublishesTheAnswerToTheRequestInFlightInTheWorldFrame) {
  FakeLink link;
  PredictionClient client = make_client(link);
  client.step(at(0), 0);
  ASSERT_EQ(link.sent.size(), 1U);
  EXPECT_EQ(client.latest(), nullptr) << "nothing before the response is read";
  client.step(at(0.1), 0);
  const auto p = client.latest();
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p->source, PredictionSource::kGround);
  EXPECT_EQ(p->request_id, 1U);
  EXPECT_EQ(p->latency, at(0.1));
  // World frame: the block spans x in [-10, 10], z in [0, 10].
  for (const auto& v : p->surface.vertices) {
    ASSERT_GT(v.x(), -12.0F);
    ASSERT_LT(v.x(), 12.0F);
    ASSERT_GT(v.z(), -0.5F);
  }
  EXPECT_EQ(client.stats().responses_accepted, 1U);
  // Next request only after the period.
  client.step(at(0.5), 0);
  EXPECT_EQ(link.sent.size(), 1U);
  client.step(at(1.05), 0);
  EXPECT_EQ(link.sent.size(), 2U);
}

TEST_F(ClientTest, ManyNewVoxelsAskEarly) {
  FakeLink link;
  PredictionClient client = make_client(link);
  client.step(at(0), 100);
  client.step(at(0.1), 100);
  client.step(at(0.2), 100 + 1999);
  EXPECT_EQ(link.sent.size(), 1U);
  client.step(at(0.3), 100 + 2000);
  EXPECT_EQ(link.sent.size(), 2U);
}

TEST_F(ClientTest, CorruptStaleAndMismatchedResponsesChangeNothing) {
  FakeLink link;
  link.answering = false;
  PredictionClient client = make_client(link);
  client.step(at(0), 0);
  ASSERT_EQ(link.sent.size(), 1U);
  // Garbage, and a truncated copy of a real answer.
  link.inbox.push_back({1, 2, 3, 4, 5});
  FakeLink helper;
  helper.answer(link.sent[0]);
  auto truncated = helper.inbox.front();
  truncated.resize(truncated.size() / 2);
  link.inbox.push_back(truncated);
  // An answer to another request id.
  PredictionRequest other;
  ASSERT_TRUE(decode_request(link.sent[0], other).is_ok());
  other.request_id = 77;
  std::vector<std::uint8_t> other_bytes;
  ASSERT_TRUE(encode_request(other, other_bytes).is_ok());
  helper.inbox.clear();
  helper.answer(other_bytes);
  link.inbox.push_back(helper.inbox.front());
  // The right id with someone else's normalisation.
  PredictionResponse mismatched;
  ASSERT_TRUE(decode_response(link.inbox.back(), mismatched).is_ok());
  mismatched.request_id = 1;
  mismatched.normalisation.scale *= 2;
  std::vector<std::uint8_t> mismatched_bytes;
  ASSERT_TRUE(encode_response(mismatched, mismatched_bytes).is_ok());
  link.inbox.push_back(mismatched_bytes);

  client.step(at(0.1), 0);
  EXPECT_EQ(client.stats().rejected_corrupt, 3U);
  EXPECT_EQ(client.stats().rejected_stale, 1U);
  EXPECT_EQ(client.stats().responses_accepted, 0U);
  EXPECT_EQ(client.latest(), nullptr);
  // The real answer still counts, once; a second copy of it is stale.
  link.answer(link.sent[0]);
  link.inbox.push_back(link.inbox.back());
  client.step(at(0.2), 0);
  EXPECT_EQ(client.stats().responses_accepted, 1U);
  EXPECT_EQ(client.stats().rejected_stale, 2U);
  ASSERT_NE(client.latest(), nullptr);
}

TEST_F(ClientTest, MissedDeadlinesFallBackAndAGoodAnswerSwitchesBack) {
  FakeLink link;
  link.answering = false;
  PredictionClient client = make_client(link);
  double t = 0;
  for (; t < 3.5; t += 0.1) client.step(at(t), 0);
  // Two requests missed their 1.5 s deadline: on the onboard predictor since the second.
  EXPECT_EQ(client.stats().timeouts, 2U);
  EXPECT_TRUE(client.stats().on_fallback);
  auto p = client.latest();
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p->source, PredictionSource::kOnboard);
  // It keeps probing the link and runs the onboard predictor at its own rate.
  const auto runs = client.stats().fallback_runs;
  for (; t < 6.0; t += 0.1) client.step(at(t), 0);
  EXPECT_GE(client.stats().fallback_runs, runs + 2);
  EXPECT_GE(link.sent.size(), 4U);
  // The link comes back: the next answer is taken and the client returns to the ground.
  link.answering = true;
  for (; t < 8.0; t += 0.1) client.step(at(t), 0);
  EXPECT_FALSE(client.stats().on_fallback);
  EXPECT_EQ(client.stats().switches_to_ground, 1U);
  p = client.latest();
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p->source, PredictionSource::kGround);
}

TEST_F(ClientTest, ALinkThatRefusesASendFallsBackAtOnce) {
  FakeLink link;
  link.refuse = true;
  PredictionClient client = make_client(link);
  client.step(at(0), 0);
  EXPECT_EQ(client.stats().send_failures, 1U);
  EXPECT_TRUE(client.stats().on_fallback);
  ASSERT_NE(client.latest(), nullptr);
  EXPECT_EQ(client.latest()->source, PredictionSource::kOnboard);
}

}  // namespace
}  // namespace flyco::prediction
