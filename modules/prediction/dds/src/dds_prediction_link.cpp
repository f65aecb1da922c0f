// SPDX-License-Identifier: Apache-2.0
#include "flyco/prediction/dds_prediction_link.hpp"

#include <chrono>

namespace flyco::prediction {

platform::Status DdsPredictionLink::create(platform::dds::Participant& participant, std::unique_ptr<DdsPredictionLink>& out) {
  std::unique_ptr<DdsPredictionLink> link(new DdsPredictionLink());
  if (auto s = participant.make_writer(kRequestTopic, prediction_topic_options(), link->requests_); !s.is_ok()) return s;
  if (auto s = participant.make_reader(kResponseTopic, prediction_topic_options(), link->responses_); !s.is_ok()) return s;
  out = std::move(link);
  return platform::Status::ok();
}

platform::Status DdsPredictionLink::send_request(std::span<const std::uint8_t> message) {
  const auto now = std::chrono::steady_clock::now().time_since_epoch();
  return requests_->write(message, std::chrono::duration_cast<std::chrono::nanoseconds>(now).count());
}

bool DdsPredictionLink::receive_response(std::vector<std::uint8_t>& out, std::chrono::milliseconds timeout) {
  if (!responses_->take(packet_, timeout)) return false;
  out.swap(packet_.payload);
  return true;
}

}  // namespace flyco::prediction
