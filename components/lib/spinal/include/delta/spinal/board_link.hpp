#pragma once
// The board side of rosserial v2, as Spinal's firmware runs it (used by the emulated board):
// answers a sync query with a time request and one TopicInfo per publisher (ids 150+i) and per
// subscriber (ids 100+i), drops its own publications until configured, asks for the time every
// 2.5 s and falls back to unconfigured after 11 s without a reply. Bytes in, bytes out.
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "delta/spinal/frame.hpp"
#include "delta/spinal/md5.hpp"
#include "delta/spinal/ros_msgs.hpp"

namespace delta::spinal {

class BoardLink {
 public:
  using Handler = std::function<void(std::span<const uint8_t>)>;

  template <Ros1Message T>
  uint16_t AddPublisher(const std::string& name) {
    const uint16_t id = static_cast<uint16_t>(150 + publishers_.size());
    publishers_.push_back(TopicInfo{id, name, std::string(T::kType), Md5Of<T>(), 1024});
    return id;
  }
  template <Ros1Message T>
  uint16_t AddSubscriber(const std::string& name, Handler h) {
    const uint16_t id = static_cast<uint16_t>(100 + subscribers_.size());
    subscribers_.push_back(TopicInfo{id, name, std::string(T::kType), Md5Of<T>(), 512});
    handlers_.push_back(std::move(h));
    return id;
  }

  // Received bytes at board time `now`; returns the bytes to transmit.
  std::vector<uint8_t> OnBytes(std::span<const uint8_t> bytes, core::Time now);
  // Periodic work (time requests, sync timeout); returns bytes to transmit.
  std::vector<uint8_t> Spin(core::Time now);
  // A publication; empty until the host has configured the link.
  template <Ros1Message T>
  std::vector<uint8_t> Publish(uint16_t id, const T& m) {
    if (!configured_) return {};
    ++published_;
    return EncodeMessage(id, m);
  }
  bool configured() const { return configured_; }
  // Fault injection (tests): announce `topic` with this md5 instead of its type's, as a board
  // with other message definitions would; false when the board has no such topic.
  bool AnnounceMd5(const std::string& topic, const std::string& md5) {
    for (auto* list : {&publishers_, &subscribers_}) {
      for (auto& t : *list) {
        if (t.topic_name == topic) return t.md5sum = md5, true;
      }
    }
    return false;
  }
  // Board clock: host time from the last time reply plus the ticks since (as Spinal's now()).
  Ros1Time Now(int64_t now_ns) const;
  uint64_t dropped_unknown() const { return dropped_unknown_; }
  uint64_t published() const { return published_; }
  const DecoderStats& decoder_stats() const { return decoder_.stats(); }

 private:
  std::vector<uint8_t> Negotiate(int64_t now_ns);
  std::vector<TopicInfo> publishers_, subscribers_;
  std::vector<Handler> handlers_;
  FrameDecoder decoder_{512};
  std::vector<Frame> frames_;
  bool configured_ = false;
  int64_t last_time_request_ns_ = 0, last_time_reply_ns_ = 0, time_request_sent_ns_ = 0;
  int64_t offset_ns_ = 0;
  uint64_t dropped_unknown_ = 0, published_ = 0;
};

}  // namespace delta::spinal
