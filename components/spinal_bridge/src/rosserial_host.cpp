#include "delta/spinal_bridge/rosserial_host.hpp"

#include "delta/spinal/ros_msgs.hpp"

namespace delta::spinal_bridge {

using spinal::Frame;

RosserialHost::RosserialHost(ErrorSink errors) : errors_(std::move(errors)) { frames_.reserve(16); }

std::vector<uint8_t> RosserialHost::SyncQuery() {
  ++stats_.negotiations;
  topics_.clear();
  refusals_.clear();
  auto f = spinal::EncodeFrame(spinal::kTopicPublisher, {});
  ++stats_.frames_out;
  stats_.bytes_out += f.size();
  return f;
}

std::nullopt_t RosserialHost::Refuse(const std::string& why) {
  errors_(why);
  return std::nullopt;
}

const AnnouncedTopic* RosserialHost::FindPublisher(const std::string& name) const {
  for (const auto& [id, t] : topics_) {
    if (t.board_publishes && t.name == name) return &t;
  }
  return nullptr;
}

const AnnouncedTopic* RosserialHost::FindSubscriber(const std::string& name) const {
  for (const auto& [id, t] : topics_) {
    if (!t.board_publishes && t.name == name) return &t;
  }
  return nullptr;
}

bool RosserialHost::Connected(int64_t now_ns, int64_t timeout_ns) const {
  return last_time_request_ns_ >= 0 && now_ns - last_time_request_ns_ <= timeout_ns && !topics_.empty();
}

void RosserialHost::OnTopicInfo(const Frame& f, bool board_publishes) {
  spinal::TopicInfo info;
  try {
    info = spinal::Deserialize<spinal::TopicInfo>(f.payload);
  } catch (const spinal::DecodeError& e) {
    ++stats_.decode_errors;
    const std::string why = std::string("negotiation: malformed TopicInfo: ") + e.what();
    refusals_["(malformed TopicInfo)"] = why;
    errors_(why);
    return;
  }
  // The md5 selects the firmware generation; an unknown type or md5 is refused, never guessed.
  std::string expected;
  const spinal::MessageTypeInfo* match = nullptr;
  for (const auto& t : spinal::AllMessageTypes()) {
    if (t.type != info.message_type) continue;
    const std::string md5 = spinal::Ros1Md5(t.definition);
    expected += (expected.empty() ? "" : " or ") + md5;
    if (md5 == info.md5sum) match = &t;
  }
  if (!match) {
    ++stats_.refused_topics;
    const std::string why = "negotiation: topic '" + info.topic_name + "' (" + info.message_type +
                            "): md5 mismatch, expected " + (expected.empty() ? std::string("a known type") : expected) +
                            ", received " + info.md5sum + "; topic refused";
    refusals_[info.topic_name] = why;
    errors_(why);
    return;
  }
  refusals_.erase(info.topic_name);
  AnnouncedTopic t;
  t.id = info.topic_id;
  t.name = info.topic_name;
  t.type = info.message_type;
  t.md5 = info.md5sum;
  t.variant = std::string(match->variant);
  t.board_publishes = board_publishes;
  t.buffer_size = info.buffer_size;
  topics_[t.id] = t;
}

std::vector<uint8_t> RosserialHost::OnBytes(std::span<const uint8_t> bytes, int64_t now_ns,
                                            const spinal::Ros1Time& wall) {
  std::vector<uint8_t> reply;
  frames_.clear();
  decoder_.Feed(bytes, frames_, core::Time{now_ns});
  for (const Frame& f : frames_) {
    ++stats_.frames_in;
    switch (f.topic) {
      case spinal::kTopicPublisher:
      case spinal::TopicInfo::kIdServiceServer:
      case spinal::TopicInfo::kIdServiceClient:
        OnTopicInfo(f, true);
        break;
      case spinal::kTopicSubscriber:
      case spinal::TopicInfo::kIdServiceServer + 1:
      case spinal::TopicInfo::kIdServiceClient + 1:
        OnTopicInfo(f, false);
        break;
      case spinal::kTopicTime: {
        ++stats_.time_requests;
        last_time_request_ns_ = now_ns;
        const auto frame = spinal::EncodeMessage(spinal::kTopicTime, spinal::Time{wall});
        reply.insert(reply.end(), frame.begin(), frame.end());
        ++stats_.frames_out;
        stats_.bytes_out += frame.size();
        break;
      }
      case spinal::kTopicLog: {
        try {
          const auto log = spinal::Deserialize<spinal::Log>(f.payload);
          errors_("board log (level " + std::to_string(log.level) + "): " + log.msg);
        } catch (const spinal::DecodeError& e) {
          ++stats_.decode_errors;
        }
        break;
      }
      default: {
        auto it = topics_.find(f.topic);
        if (it == topics_.end() || !it->second.board_publishes) {
          ++stats_.unknown_ids;
          break;
        }
        auto h = handlers_.find(it->second.name);
        if (h != handlers_.end()) {
          try {
            h->second(it->second, f.payload);
          } catch (const spinal::DecodeError& e) {
            ++stats_.decode_errors;
            errors_(std::string("topic '") + it->second.name + "': " + e.what());
          }
        }
      }
    }
  }
  return reply;
}

}  // namespace delta::spinal_bridge
