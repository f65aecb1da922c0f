// SPDX-License-Identifier: Apache-2.0
// flyco-ground: the ground station's prediction service on the 4G link.
//
//   flyco-ground [--domain N] [--index I] [--peer HOST[:PORT]]... [--interface ADDR]
//                [--max-message-size BYTES] [--duration SECONDS] [--predictor geometric|onnx:FILE]
//
// The predictor is the geometric one unless an ONNX model with the paper's contract is given
// (modules/prediction/onnx/onnx_predictor.hpp).
//
// Discovery is unicast to the listed peers (the drone's VPN address on a real link); the
// participant index must be fixed or auto, never none (hal-protocols.md 5.2). SIGINT or
// SIGTERM stops it; the last line is its counters.
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "flyco/prediction/dds_prediction_link.hpp"
#include "flyco/prediction/geometric_predictor.hpp"
#include "flyco/prediction/onnx_predictor.hpp"
#include "ground_service.hpp"

namespace {

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

int usage(const char* why) {
  std::fprintf(stderr,
               "flyco-ground: %s\nusage: flyco-ground [--domain N] [--index I] [--peer HOST[:PORT]]... [--interface ADDR]\n"
               "                    [--max-message-size BYTES] [--duration SECONDS] [--predictor geometric|onnx:FILE]\n",
               why);
  return 2;
}

bool parse_number(const char* text, long min, long max, long& out) {
  char* end = nullptr;
  out = std::strtol(text, &end, 10);
  return end != text && *end == '\0' && out >= min && out <= max;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace flyco;
  platform::dds::DdsLinkConfig link;
  link.participant_index = 1;
  long duration_s = 0;
  std::string predictor_name = "geometric";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has_value = i + 1 < argc;
    long v = 0;
    if (a == "--domain" && has_value) {
      if (!parse_number(argv[++i], 0, 230, v)) return usage("--domain takes 0..230");
      link.domain_id = std::uint32_t(v);
    } else if (a == "--index" && has_value) {
      if (!parse_number(argv[++i], -1, 119, v)) return usage("--index takes -1 (auto) or 0..119");
      link.participant_index = int(v);
    } else if (a == "--peer" && has_value) {
      link.peers.emplace_back(argv[++i]);
    } else if (a == "--interface" && has_value) {
      link.interface_address = argv[++i];
    } else if (a == "--max-message-size" && has_value) {
      if (!parse_number(argv[++i], 512, 65000, v)) return usage("--max-message-size takes 512..65000");
      link.max_message_size = std::uint32_t(v);
    } else if (a == "--predictor" && has_value) {
      predictor_name = argv[++i];
      if (predictor_name != "geometric" && predictor_name.rfind("onnx:", 0) != 0) {
        return usage("--predictor takes geometric or onnx:FILE");
      }
    } else if (a == "--duration" && has_value) {
      if (!parse_number(argv[++i], 0, 1000000, duration_s)) return usage("--duration takes whole seconds");
    } else {
      return usage(("unknown or incomplete argument '" + a + "'").c_str());
    }
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);

  std::unique_ptr<platform::dds::Participant> participant;
  if (auto s = platform::dds::Participant::create(link, participant); !s.is_ok()) {
    std::fprintf(stderr, "flyco-ground: %s\n", s.message().c_str());
    return 1;
  }
  std::unique_ptr<platform::dds::PacketReader> requests;
  std::unique_ptr<platform::dds::PacketWriter> responses;
  if (auto s = participant->make_reader(prediction::kRequestTopic, prediction::prediction_topic_options(), requests); !s.is_ok()) {
    std::fprintf(stderr, "flyco-ground: %s\n", s.message().c_str());
    return 1;
  }
  if (auto s = participant->make_writer(prediction::kResponseTopic, prediction::prediction_topic_options(), responses); !s.is_ok()) {
    std::fprintf(stderr, "flyco-ground: %s\n", s.message().c_str());
    return 1;
  }
  std::unique_ptr<prediction::Predictor> predictor;
  if (predictor_name == "geometric") {
    predictor = std::make_unique<prediction::GeometricPredictor>();
  } else {
    prediction::OnnxPredictorConfig onnx;
    onnx.model_path = predictor_name.substr(5);
    std::unique_ptr<prediction::OnnxPredictor> learned;
    if (auto s = prediction::OnnxPredictor::load(onnx, learned); !s.is_ok()) {
      std::fprintf(stderr, "flyco-ground: %s\n", s.message().c_str());
      return 1;
    }
    predictor = std::move(learned);
  }
  std::unique_ptr<platform::dds::PacketReader> telemetry;
  if (auto s = participant->make_reader(prediction::kTelemetryTopic, prediction::telemetry_topic_options(), telemetry); !s.is_ok()) {
    std::fprintf(stderr, "flyco-ground: %s\n", s.message().c_str());
    return 1;
  }
  ground::GroundService service(*predictor, *requests, *responses);
  service.attach_telemetry(*telemetry);
  std::printf("flyco-ground: serving %s predictions on DDS domain %u as participant %d, %zu peer(s)\n", predictor->name().c_str(),
              link.domain_id, link.participant_index, link.peers.size());
  std::fflush(stdout);
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(duration_s);
  while (g_stop == 0 && (duration_s == 0 || std::chrono::steady_clock::now() < end)) {
    service.serve_once(std::chrono::milliseconds(200));
  }
  const ground::GroundServiceStats st = service.stats();
  std::printf("flyco-ground: received %llu answered %llu rejected_corrupt %llu rejected_stale %llu predictor_failures %llu "
              "telemetry %llu telemetry_rejected %llu telemetry_deadline_misses %u\n",
              static_cast<unsigned long long>(st.received), static_cast<unsigned long long>(st.answered),
              static_cast<unsigned long long>(st.rejected_corrupt), static_cast<unsigned long long>(st.rejected_stale),
              static_cast<unsigned long long>(st.predictor_failures), static_cast<unsigned long long>(st.telemetry_received),
              static_cast<unsigned long long>(st.telemetry_rejected), service.telemetry_deadline_misses());
  telemetry.reset();
  responses.reset();
  requests.reset();
  participant.reset();
  return 0;
}
