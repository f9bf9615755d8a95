#pragma once
// rosserial protocol v2 framing:
//   FF FE | len_lo len_hi | 255-((len_lo+len_hi)%256) | id_lo id_hi | payload | 255-((id+payload)%256)
// The decoder is incremental and resynchronises after garbage, bad checksums, oversize lengths and
// stale partial frames (the board abandons a partial frame after 20 ms): on any failure it drops
// one byte and searches for the next FF FE, so a valid frame right after a broken one is kept.
#include <cstdint>
#include <span>
#include <vector>

#include "delta/core/time.hpp"
#include "delta/spinal/ros1_codec.hpp"

namespace delta::spinal {

inline constexpr uint16_t kTopicPublisher = 0, kTopicSubscriber = 1, kTopicLog = 7, kTopicTime = 10, kTopicTxStop = 11;
inline constexpr size_t kFrameOverhead = 8;

struct Frame {
  uint16_t topic = 0;
  std::vector<uint8_t> payload;
};

// Throws std::length_error for payloads above 65535 bytes.
std::vector<uint8_t> EncodeFrame(uint16_t topic, std::span<const uint8_t> payload);

template <Ros1Message T>
std::vector<uint8_t> EncodeMessage(uint16_t topic, const T& m) {
  const auto payload = Serialize(m);
  return EncodeFrame(topic, payload);
}

struct DecoderStats {
  uint64_t frames = 0;
  uint64_t bytes = 0;
  uint64_t garbage_bytes = 0;  // bytes outside any frame
  uint64_t header_checksum_errors = 0;
  uint64_t body_checksum_errors = 0;
  uint64_t oversize = 0;  // announced length above the limit
  uint64_t timeouts = 0;  // partial frames abandoned
};

class FrameDecoder {
 public:
  // `max_payload`: the receiving side's message buffer (the host reads board frames of up to
  // 1024 bytes; the board accepts 512). `partial_timeout`: 20 ms as on the board.
  explicit FrameDecoder(size_t max_payload = 1024, core::Duration partial_timeout = std::chrono::milliseconds(20));
  // Appends every complete, valid frame to `out`. `now` (monotonic) ages partial frames.
  void Feed(std::span<const uint8_t> bytes, std::vector<Frame>& out, core::Time now = {});
  // Drops a partial frame older than the timeout (call when no bytes arrive).
  void Poll(core::Time now, std::vector<Frame>& out);
  const DecoderStats& stats() const { return stats_; }
  size_t buffered() const { return buf_.size(); }

 private:
  void Parse(std::vector<Frame>& out);
  void DropOne(uint64_t& counter);
  size_t max_payload_;
  int64_t timeout_ns_;
  std::vector<uint8_t> buf_;
  int64_t partial_since_ns_ = -1;
  DecoderStats stats_;
};

}  // namespace delta::spinal
