#include "delta/spinal/frame.hpp"

#include <stdexcept>
#include <string>

namespace delta::spinal {

std::vector<uint8_t> EncodeFrame(uint16_t topic, std::span<const uint8_t> payload) {
  if (payload.size() > 0xFFFF)
    throw std::length_error("rosserial frame payload of " + std::to_string(payload.size()) + " bytes exceeds 65535");
  const auto len = static_cast<uint16_t>(payload.size());
  std::vector<uint8_t> f;
  f.reserve(payload.size() + kFrameOverhead);
  const uint8_t len_lo = len & 0xFF, len_hi = len >> 8, id_lo = topic & 0xFF, id_hi = topic >> 8;
  f.insert(f.end(), {0xFF, 0xFE, len_lo, len_hi, static_cast<uint8_t>(255 - ((len_lo + len_hi) % 256)), id_lo, id_hi});
  unsigned sum = id_lo + id_hi;
  for (uint8_t b : payload) sum += b;
  f.insert(f.end(), payload.begin(), payload.end());
  f.push_back(static_cast<uint8_t>(255 - (sum % 256)));
  return f;
}

FrameDecoder::FrameDecoder(size_t max_payload, core::Duration partial_timeout)
    : max_payload_(max_payload), timeout_ns_(partial_timeout.count()) {
  buf_.reserve(max_payload + kFrameOverhead);
}

void FrameDecoder::DropOne(uint64_t& counter) {
  ++counter;
  buf_.erase(buf_.begin());
  partial_since_ns_ = -1;
}

void FrameDecoder::Feed(std::span<const uint8_t> bytes, std::vector<Frame>& out, core::Time now) {
  stats_.bytes += bytes.size();
  Poll(now, out);
  buf_.insert(buf_.end(), bytes.begin(), bytes.end());
  Parse(out);
  if (!buf_.empty() && partial_since_ns_ < 0) partial_since_ns_ = now.ns;
}

void FrameDecoder::Poll(core::Time now, std::vector<Frame>& out) {
  const int64_t now_ns = now.ns;
  if (partial_since_ns_ >= 0 && !buf_.empty() && now_ns - partial_since_ns_ > timeout_ns_) {
    DropOne(stats_.timeouts);
    Parse(out);
    if (!buf_.empty()) partial_since_ns_ = now_ns;
  }
}

void FrameDecoder::Parse(std::vector<Frame>& out) {
  for (;;) {
    // Search the sync pair.
    size_t skip = 0;
    while (skip < buf_.size() && buf_[skip] != 0xFF) ++skip;
    if (skip) {
      stats_.garbage_bytes += skip;
      buf_.erase(buf_.begin(), buf_.begin() + static_cast<long>(skip));
      partial_since_ns_ = -1;
    }
    if (buf_.size() < 2) return;
    if (buf_[1] != 0xFE) {
      DropOne(stats_.garbage_bytes);
      continue;
    }
    if (buf_.size() < 5) return;
    const unsigned len = buf_[2] | (buf_[3] << 8);
    if ((buf_[2] + buf_[3] + buf_[4]) % 256 != 255) {
      DropOne(stats_.header_checksum_errors);
      continue;
    }
    if (len > max_payload_) {
      DropOne(stats_.oversize);
      continue;
    }
    if (buf_.size() < len + kFrameOverhead) return;
    unsigned sum = 0;
    for (size_t i = 5; i < 7 + len + 1; ++i) sum += buf_[i];
    if (sum % 256 != 255) {
      DropOne(stats_.body_checksum_errors);
      continue;
    }
    Frame f;
    f.topic = static_cast<uint16_t>(buf_[5] | (buf_[6] << 8));
    f.payload.assign(buf_.begin() + 7, buf_.begin() + 7 + len);
    out.push_back(std::move(f));
    ++stats_.frames;
    buf_.erase(buf_.begin(), buf_.begin() + static_cast<long>(len + kFrameOverhead));
    partial_since_ns_ = -1;
  }
}

}  // namespace delta::spinal
