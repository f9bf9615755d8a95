#pragma once
// Little-endian encoding of MCAP's field types (integers, uint32-prefixed strings and byte
// arrays, uint32-byte-length maps) into a growing buffer, and the bounds-checked decoding of
// them: a short or corrupt record is an error naming the field, never a read past its end.
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "mcap_format.hpp"

namespace delta::recording {

class ByteWriter {
 public:
  template <class U>
  void Put(U v) {
    for (size_t i = 0; i < sizeof(U); ++i) buf_.push_back(static_cast<uint8_t>(static_cast<uint64_t>(v) >> (8 * i)));
  }
  void PutString(std::string_view s) {
    Put<uint32_t>(static_cast<uint32_t>(s.size()));
    PutRaw({reinterpret_cast<const uint8_t*>(s.data()), s.size()});
  }
  void PutRaw(std::span<const uint8_t> b) { buf_.insert(buf_.end(), b.begin(), b.end()); }
  // Starts a record; Finish() fills in its length.
  size_t BeginRecord(Op op) {
    Put<uint8_t>(static_cast<uint8_t>(op));
    const size_t at = buf_.size();
    Put<uint64_t>(0);
    return at;
  }
  void FinishRecord(size_t length_at) { Patch<uint64_t>(length_at, buf_.size() - length_at - 8); }
  template <class U>
  void Patch(size_t at, U v) {
    for (size_t i = 0; i < sizeof(U); ++i) buf_[at + i] = static_cast<uint8_t>(static_cast<uint64_t>(v) >> (8 * i));
  }
  size_t size() const { return buf_.size(); }
  const std::vector<uint8_t>& bytes() const { return buf_; }
  void clear() { buf_.clear(); }

 private:
  std::vector<uint8_t> buf_;
};

class ByteReader {
 public:
  // `what` names the record in errors ("Channel record at byte 1234").
  ByteReader(std::span<const uint8_t> b, std::string what) : b_(b), what_(std::move(what)) {}
  template <class U>
  U Get(const char* field) {
    Need(sizeof(U), field);
    uint64_t v = 0;
    for (size_t i = 0; i < sizeof(U); ++i) v |= static_cast<uint64_t>(b_[pos_ + i]) << (8 * i);
    pos_ += sizeof(U);
    return static_cast<U>(v);
  }
  std::string GetString(const char* field) {
    const auto n = Get<uint32_t>(field);
    auto raw = GetRaw(n, field);
    return {reinterpret_cast<const char*>(raw.data()), raw.size()};
  }
  std::span<const uint8_t> GetRaw(uint64_t n, const char* field) {
    Need(n, field);
    auto out = b_.subspan(pos_, n);
    pos_ += n;
    return out;
  }
  std::span<const uint8_t> Rest() { return GetRaw(b_.size() - pos_, "data"); }
  size_t pos() const { return pos_; }
  size_t remaining() const { return b_.size() - pos_; }

 private:
  void Need(uint64_t n, const char* field) const;
  std::span<const uint8_t> b_;
  std::string what_;
  size_t pos_ = 0;
};

}  // namespace delta::recording
