// SPDX-License-Identifier: Apache-2.0
#include "flyco/platform/dds/dds_link.hpp"

#include <dds/dds.h>

#include <algorithm>
#include <cstdio>

#include "flyco_link.h"

namespace flyco::platform::dds {

namespace {

Status dds_error(const std::string& what, dds_return_t rc) {
  return Status::error("DDS: " + what + " failed: " + dds_strretcode(rc < 0 ? -rc : rc));
}

dds_qos_t* make_qos(const TopicOptions& o) {
  dds_qos_t* q = dds_create_qos();
  dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, std::max(1, o.history));
  if (o.qos == TopicQos::kCommand) {
    // Reliable on both ends, set explicitly (hal-protocols.md 5.1); keep-last 1 means a write
    // never waits for an old sample's acknowledgement: the new one replaces it.
    dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
    dds_qset_lifespan(q, DDS_MSECS(o.lifespan.count()));
  } else {
    dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
    dds_qset_deadline(q, DDS_MSECS(o.deadline.count()));
  }
  return q;
}

}  // namespace

std::uint16_t discovery_port(std::uint32_t domain_id, int participant_index) {
  return static_cast<std::uint16_t>(7400 + 250 * domain_id + 10 + 2 * participant_index);
}
std::uint16_t data_port(std::uint32_t domain_id, int participant_index) {
  return static_cast<std::uint16_t>(discovery_port(domain_id, participant_index) + 1);
}

std::string cyclone_config_xml(const DdsLinkConfig& c) {
  std::string x = "<CycloneDDS xmlns=\"https://cdds.io/config\"><Domain Id=\"any\"><General>";
  x += "<Interfaces><NetworkInterface address=\"" + c.interface_address + "\" multicast=\"false\"/></Interfaces>";
  x += "<AllowMulticast>false</AllowMulticast>";
  x += "<MaxMessageSize>" + std::to_string(c.max_message_size) + "B</MaxMessageSize>";
  x += "</General><Discovery>";
  // Without a participant index, unicast-only discovery silently finds nobody in 0.10.
  x += "<ParticipantIndex>" + (c.participant_index < 0 ? std::string("auto") : std::to_string(c.participant_index)) +
       "</ParticipantIndex>";
  x += "<MaxAutoParticipantIndex>" + std::to_string(c.max_auto_participant_index) + "</MaxAutoParticipantIndex>";
  x += "<Peers>";
  for (const auto& p : c.peers) x += "<Peer Address=\"" + p + "\"/>";
  x += "</Peers>";
  x += "<SPDPInterval>" + std::to_string(c.spdp_interval.count()) + "ms</SPDPInterval>";
  x += "<LeaseDuration>" + std::to_string(c.lease_duration.count()) + "ms</LeaseDuration>";
  x += "</Discovery></Domain></CycloneDDS>";
  return x;
}

Status Participant::create(const DdsLinkConfig& config, std::unique_ptr<Participant>& out) {
  if (config.participant_index > 119) return Status::error("DDS: participant_index must be below 120");
  if (config.max_message_size < 512) return Status::error("DDS: max_message_size below 512 B");
  for (const auto& p : config.peers) {
    if (p.find_first_of("<>\"&") != std::string::npos) return Status::error("DDS: peer address '" + p + "' is not an address");
  }
  const std::string xml = cyclone_config_xml(config);
  const dds_entity_t domain = dds_create_domain(config.domain_id, xml.c_str());
  if (domain < 0) return dds_error("creating domain " + std::to_string(config.domain_id) + " with " + xml, domain);
  const dds_entity_t participant = dds_create_participant(config.domain_id, nullptr, nullptr);
  if (participant < 0) {
    dds_delete(domain);
    return dds_error("creating the participant", participant);
  }
  out.reset(new Participant(domain, participant));
  return Status::ok();
}

Participant::~Participant() {
  dds_delete(participant_);
  dds_delete(domain_);
}

Status Participant::topic(const std::string& name, std::int32_t& out) {
  for (const auto& [n, t] : topics_) {
    if (n == name) {
      out = t;
      return Status::ok();
    }
  }
  const dds_entity_t t = dds_create_topic(participant_, &flyco_link_Packet_desc, name.c_str(), nullptr, nullptr);
  if (t < 0) return dds_error("creating topic " + name, t);
  topics_.emplace_back(name, t);
  out = t;
  return Status::ok();
}

Status Participant::make_writer(const std::string& name, const TopicOptions& options, std::unique_ptr<PacketWriter>& out) {
  std::int32_t t = 0;
  if (Status s = topic(name, t); !s.is_ok()) return s;
  dds_qos_t* q = make_qos(options);
  const dds_entity_t w = dds_create_writer(participant_, t, q, nullptr);
  dds_delete_qos(q);
  if (w < 0) return dds_error("creating a writer on " + name, w);
  out.reset(new PacketWriter(w));
  return Status::ok();
}

Status Participant::make_reader(const std::string& name, const TopicOptions& options, std::unique_ptr<PacketReader>& out) {
  std::int32_t t = 0;
  if (Status s = topic(name, t); !s.is_ok()) return s;
  dds_qos_t* q = make_qos(options);
  const dds_entity_t r = dds_create_reader(participant_, t, q, nullptr);
  dds_delete_qos(q);
  if (r < 0) return dds_error("creating a reader on " + name, r);
  const dds_entity_t ws = dds_create_waitset(participant_);
  const dds_entity_t cond = dds_create_readcondition(r, DDS_ANY_STATE);
  if (ws < 0 || cond < 0 || dds_waitset_attach(ws, cond, r) < 0) {
    dds_delete(r);
    return Status::error("DDS: creating the wait set for " + name + " failed");
  }
  out.reset(new PacketReader(r, ws));
  return Status::ok();
}

PacketWriter::~PacketWriter() { dds_delete(entity_); }

Status PacketWriter::write(std::span<const std::uint8_t> payload, std::int64_t t_send_ns) {
  flyco_link_Packet sample{};
  sample.number = ++sequence_;
  sample.t_send_ns = t_send_ns;
  // The sample borrows the caller's bytes: DDS serialises them inside dds_write.
  sample.payload._buffer = const_cast<std::uint8_t*>(payload.data());
  sample.payload._length = static_cast<std::uint32_t>(payload.size());
  sample.payload._maximum = sample.payload._length;
  sample.payload._release = false;
  const dds_return_t rc = dds_write(entity_, &sample);
  if (rc < 0) return dds_error("write", rc);
  return Status::ok();
}

std::uint32_t PacketWriter::matched_readers() const {
  dds_publication_matched_status_t s{};
  if (dds_get_publication_matched_status(entity_, &s) < 0) return 0;
  return s.current_count;
}

PacketReader::~PacketReader() {
  dds_delete(waitset_);
  dds_delete(reader_);  // deletes its read condition too
}

bool PacketReader::take(ReceivedPacket& out, std::chrono::milliseconds timeout) {
  for (int attempt = 0; attempt < 2; ++attempt) {
    void* samples[1] = {nullptr};
    dds_sample_info_t info[1];
    const dds_return_t n = dds_take(reader_, samples, info, 1, 1);  // loaned sample
    if (n > 0) {
      bool got = false;
      if (info[0].valid_data) {
        const auto* p = static_cast<const flyco_link_Packet*>(samples[0]);
        out.sequence = p->number;
        out.t_send_ns = p->t_send_ns;
        out.payload.assign(p->payload._buffer, p->payload._buffer + p->payload._length);
        got = true;
      }
      dds_return_loan(reader_, samples, n);
      if (got) return true;
      continue;  // a state change (writer gone), not data: look once more
    }
    if (attempt == 0 && timeout.count() > 0) {
      dds_waitset_wait(waitset_, nullptr, 0, DDS_MSECS(timeout.count()));
    } else {
      break;
    }
  }
  return false;
}

std::uint32_t PacketReader::matched_writers() const {
  dds_subscription_matched_status_t s{};
  if (dds_get_subscription_matched_status(reader_, &s) < 0) return 0;
  return s.current_count;
}

std::uint32_t PacketReader::deadline_misses() const {
  dds_requested_deadline_missed_status_t s{};
  if (dds_get_requested_deadline_missed_status(reader_, &s) < 0) return 0;
  return s.total_count;
}

}  // namespace flyco::platform::dds
