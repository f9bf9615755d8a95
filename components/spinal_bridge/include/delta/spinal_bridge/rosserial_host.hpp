#pragma once
// Host side of rosserial protocol v2, as pure logic (bytes in, bytes out, time injected): the
// sync query, topic negotiation with md5 checks, time synchronisation, link-loss detection and
// typed publish/subscribe on the topics the board announced. The serial port and the DDS side
// live elsewhere (the bridge component); this class never blocks and never allocates per byte.
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "delta/spinal/frame.hpp"
#include "delta/spinal/md5.hpp"

namespace delta::spinal_bridge {

struct AnnouncedTopic {
  uint16_t id = 0;
  std::string name, type, md5;
  std::string variant;  // firmware generation selected by the md5 ("" if unique)
  bool board_publishes = false;
  int32_t buffer_size = 0;
};

struct HostStats {
  uint64_t frames_in = 0, frames_out = 0, bytes_out = 0;
  uint64_t time_requests = 0;
  uint64_t refused_topics = 0;  // md5 or type unknown
  uint64_t decode_errors = 0;   // payloads that did not match the announced type
  uint64_t unknown_ids = 0;     // data on ids the board never announced
  uint64_t negotiations = 0;
};

class RosserialHost {
 public:
  using Clock = std::function<spinal::Ros1Time()>;  // wall time sent to the board
  using Handler = std::function<void(const AnnouncedTopic&, std::span<const uint8_t>)>;
  using ErrorSink = std::function<void(const std::string&)>;

  explicit RosserialHost(ErrorSink errors);

  // The sync query (FF FE 00 00 FF 00 00 FF); call on connect and to re-negotiate.
  std::vector<uint8_t> SyncQuery();
  // Feeds received bytes at monotonic time `now_ns`; returns the bytes to send back (time replies).
  std::vector<uint8_t> OnBytes(std::span<const uint8_t> bytes, int64_t now_ns, const spinal::Ros1Time& wall);
  // Called for every valid frame on a board publisher's id.
  void Subscribe(const std::string& topic, Handler h) { handlers_[topic] = std::move(h); }

  // Frame for a board subscriber; std::nullopt with an error when the board did not announce
  // `topic`, or announced another type.
  template <spinal::Ros1Message T>
  std::optional<std::vector<uint8_t>> Publish(const std::string& topic, const T& msg) {
    const AnnouncedTopic* t = FindSubscriber(topic);
    if (!t) return Refuse("publish '" + topic + "': the board announced no subscriber with that name");
    if (t->type != T::kType || t->md5 != spinal::Md5Of<T>()) {
      return Refuse("publish '" + topic + "': board expects " + t->type + " (md5 " + t->md5 + "), we have " +
                    std::string(T::kType) + " (md5 " + spinal::Md5Of<T>() + ")");
    }
    auto frame = spinal::EncodeMessage(t->id, msg);
    ++stats_.frames_out;
    stats_.bytes_out += frame.size();
    return frame;
  }

  // True once the board answered the sync query and asked for the time within `timeout_ns`.
  bool Connected(int64_t now_ns, int64_t timeout_ns = 5'000'000'000) const;
  const std::map<uint16_t, AnnouncedTopic>& topics() const { return topics_; }
  const AnnouncedTopic* FindPublisher(const std::string& name) const;
  const AnnouncedTopic* FindSubscriber(const std::string& name) const;
  const HostStats& stats() const { return stats_; }
  // Topics refused in the current negotiation (name -> why, with the expected and received md5);
  // cleared by SyncQuery, an entry dropped when the board re-announces that topic acceptably.
  const std::map<std::string, std::string>& refusals() const { return refusals_; }
  const spinal::DecoderStats& decoder_stats() const { return decoder_.stats(); }

 private:
  void OnTopicInfo(const spinal::Frame& f, bool board_publishes);
  std::nullopt_t Refuse(const std::string& why);
  ErrorSink errors_;
  spinal::FrameDecoder decoder_{1024};
  std::vector<spinal::Frame> frames_;
  std::map<uint16_t, AnnouncedTopic> topics_;
  std::map<std::string, Handler> handlers_;
  std::map<std::string, std::string> refusals_;
  int64_t last_time_request_ns_ = -1;
  HostStats stats_;
};

}  // namespace delta::spinal_bridge
