// SPDX-License-Identifier: Apache-2.0
#pragma once
// The ground link over Cyclone DDS: one participant per process, configured in code for a
// cellular link (unicast discovery to listed peers, no multicast, UDP datagrams under the
// usual 4G MTU), and topics of opaque packets with QoS chosen per use:
//   kCommand   reliable, keep-last (1 by default), volatile, lifespan: requests and responses.
//              Only the newest matters, and one older than its lifespan is dropped by DDS.
//   kTelemetry best effort, keep-last, deadline: high-rate state whose gaps the reader sees
//              as missed deadlines.
// Facts behind the configuration are in ../shared/reference/hal-protocols.md section 5: with
// multicast off, Cyclone 0.10 discovers nothing unless ParticipantIndex is set.
//
// Threads: create and destroy on one thread; a writer and a reader may each be used from one
// other thread (Cyclone's calls are thread-safe). Nothing here is for a real-time thread: DDS
// allocates and locks inside.
#include <chrono>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "flyco/platform/status.hpp"

namespace flyco::platform::dds {

struct DdsLinkConfig {
  std::uint32_t domain_id = 0;        // DDSI ports: 7400 + 250 * domain_id + ...
  int participant_index = -1;         // -1: auto (probes 0..max_auto_index); else fixed 0..119
  int max_auto_participant_index = 9;
  std::string interface_address = "127.0.0.1";  // the link's interface (the VPN's, on the drone)
  std::vector<std::string> peers;     // "host" or "host:port" of the other end
  std::uint32_t max_message_size = 1400;  // B, one UDP datagram below the cellular MTU
  std::chrono::milliseconds spdp_interval{1000};  // discovery announcements
  std::chrono::milliseconds lease_duration{10000};  // a silent peer is dropped after this
};

// The Cyclone XML the config becomes (exposed for the log and for tests).
std::string cyclone_config_xml(const DdsLinkConfig& config);

// Unicast discovery ports of a participant (DDSI default port mapping).
std::uint16_t discovery_port(std::uint32_t domain_id, int participant_index);
std::uint16_t data_port(std::uint32_t domain_id, int participant_index);

enum class TopicQos { kCommand, kTelemetry };

struct TopicOptions {
  TopicQos qos = TopicQos::kCommand;
  std::chrono::milliseconds lifespan{3000};   // kCommand: older samples are not delivered
  std::chrono::milliseconds deadline{1000};   // kTelemetry: expected period bound
  int history = 1;  // keep-last depth: samples a slow reader still finds when it next looks
};

struct ReceivedPacket {
  std::uint64_t sequence = 0;
  std::int64_t t_send_ns = 0;
  std::vector<std::uint8_t> payload;
};

class Participant;

class PacketWriter {
 public:
  ~PacketWriter();
  PacketWriter(const PacketWriter&) = delete;
  PacketWriter& operator=(const PacketWriter&) = delete;
  Status write(std::span<const std::uint8_t> payload, std::int64_t t_send_ns);
  std::uint32_t matched_readers() const;  // readers discovered on the other end
  std::uint64_t written() const { return sequence_; }

 private:
  friend class Participant;
  explicit PacketWriter(std::int32_t entity) : entity_(entity) {}
  std::int32_t entity_;
  std::uint64_t sequence_ = 0;
};

class PacketReader {
 public:
  ~PacketReader();
  PacketReader(const PacketReader&) = delete;
  PacketReader& operator=(const PacketReader&) = delete;
  // Waits up to `timeout` for a packet; true with one taken into `out` (its buffer reused).
  bool take(ReceivedPacket& out, std::chrono::milliseconds timeout);
  std::uint32_t matched_writers() const;
  std::uint32_t deadline_misses() const;  // kTelemetry: total so far

 private:
  friend class Participant;
  PacketReader(std::int32_t reader, std::int32_t waitset) : reader_(reader), waitset_(waitset) {}
  std::int32_t reader_, waitset_;  // the wait set's read condition belongs to the reader
};

class Participant {
 public:
  // Creates the domain with this configuration and a participant in it. Errors name the
  // configuration problem as Cyclone reports it.
  static Status create(const DdsLinkConfig& config, std::unique_ptr<Participant>& out);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  Status make_writer(const std::string& topic, const TopicOptions& options, std::unique_ptr<PacketWriter>& out);
  Status make_reader(const std::string& topic, const TopicOptions& options, std::unique_ptr<PacketReader>& out);

 private:
  Participant(std::int32_t domain, std::int32_t participant) : domain_(domain), participant_(participant) {}
  Status topic(const std::string& name, std::int32_t& out);
  std::int32_t domain_, participant_;
  std::vector<std::pair<std::string, std::int32_t>> topics_;
};

}  // namespace flyco::platform::dds
