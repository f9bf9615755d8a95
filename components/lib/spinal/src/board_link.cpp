#include "delta/spinal/board_link.hpp"

namespace delta::spinal {

namespace {
constexpr int64_t kTimeRequestPeriodNs = 2'500'000'000;
constexpr int64_t kSyncTimeoutNs = 11'000'000'000;

void Append(std::vector<uint8_t>& out, const std::vector<uint8_t>& f) { out.insert(out.end(), f.begin(), f.end()); }
}  // namespace

std::vector<uint8_t> BoardLink::Negotiate(int64_t now_ns) {
  std::vector<uint8_t> out;
  Append(out, EncodeMessage(kTopicTime, Time{}));
  time_request_sent_ns_ = last_time_request_ns_ = now_ns;
  for (const auto& p : publishers_) Append(out, EncodeMessage(kTopicPublisher, p));
  for (const auto& s : subscribers_) Append(out, EncodeMessage(kTopicSubscriber, s));
  configured_ = true;
  last_time_reply_ns_ = now_ns;
  return out;
}

std::vector<uint8_t> BoardLink::OnBytes(std::span<const uint8_t> bytes, core::Time now) {
  const int64_t now_ns = now.ns;
  std::vector<uint8_t> out;
  frames_.clear();
  decoder_.Feed(bytes, frames_, now);
  for (const auto& f : frames_) {
    if (f.topic == kTopicPublisher) {
      Append(out, Negotiate(now_ns));
    } else if (f.topic == kTopicTxStop) {
      configured_ = false;
    } else if (f.topic == kTopicTime) {
      try {
        const Time t = Deserialize<Time>(f.payload);
        // Like the firmware: the whole round trip is added to the host's time.
        const int64_t host_ns = static_cast<int64_t>(t.data.sec) * 1'000'000'000 + t.data.nsec;
        offset_ns_ = host_ns + (now_ns - time_request_sent_ns_) - now_ns;
        last_time_reply_ns_ = now_ns;
      } catch (const DecodeError&) {
        ++dropped_unknown_;
      }
    } else if (f.topic >= 100 && f.topic < 100 + subscribers_.size()) {
      handlers_[f.topic - 100u](f.payload);
    } else {
      ++dropped_unknown_;
    }
  }
  return out;
}

std::vector<uint8_t> BoardLink::Spin(core::Time now) {
  const int64_t now_ns = now.ns;
  std::vector<uint8_t> out;
  if (!configured_) return out;
  if (now_ns - last_time_reply_ns_ > kSyncTimeoutNs) {
    configured_ = false;
    return out;
  }
  if (now_ns - last_time_request_ns_ >= kTimeRequestPeriodNs) {
    Append(out, EncodeMessage(kTopicTime, Time{}));
    time_request_sent_ns_ = last_time_request_ns_ = now_ns;
  }
  return out;
}

Ros1Time BoardLink::Now(int64_t now_ns) const {
  const int64_t t = now_ns + offset_ns_;
  return Ros1Time{static_cast<uint32_t>(t / 1'000'000'000), static_cast<uint32_t>(t % 1'000'000'000)};
}

}  // namespace delta::spinal
