#pragma once
// ROS 1 serialization (little-endian, no padding, fields in order; fixed arrays without count,
// variable arrays and strings with a uint32 count; time = uint32 sec + uint32 nsec), as the
// Spinal board's rosserial client writes it. Messages describe their fields once with
// `template <class S, class V> static void Visit(S& self, V&& v)`; the same visitor drives
// encoding, decoding and printing.
#include <array>
#include <cstdint>
#include <cstring>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace delta::spinal {

struct Ros1Time {
  uint32_t sec = 0;
  uint32_t nsec = 0;
  friend bool operator==(const Ros1Time&, const Ros1Time&) = default;
};

// A payload that does not match the announced type: names the type, the field and the offset.
class DecodeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

template <class T>
concept Ros1Message = requires {
  T::kType;
  T::kDefinition;
};

class Ros1Writer {
 public:
  explicit Ros1Writer(std::vector<uint8_t>& out) : out_(out) {}

  template <class T>
  void operator()(const char*, const T& v) {
    Put(v);
  }

  template <class T>
  void Put(const T& v) {
    if constexpr (std::is_arithmetic_v<T>) {
      const size_t at = out_.size();
      out_.resize(at + sizeof(T));
      std::memcpy(out_.data() + at, &v, sizeof(T));  // x86/ARM little-endian hosts
    } else if constexpr (std::is_same_v<T, Ros1Time>) {
      Put(v.sec);
      Put(v.nsec);
    } else if constexpr (std::is_same_v<T, std::string>) {
      Put(static_cast<uint32_t>(v.size()));
      out_.insert(out_.end(), v.begin(), v.end());
    } else if constexpr (Ros1Message<T>) {
      T::Visit(v, *this);
    } else {
      PutContainer(v);
    }
  }

 private:
  template <class E, size_t N>
  void PutContainer(const std::array<E, N>& a) {
    for (const auto& e : a) Put(e);
  }
  template <class E>
  void PutContainer(const std::vector<E>& a) {
    Put(static_cast<uint32_t>(a.size()));
    for (const auto& e : a) Put(e);
  }
  std::vector<uint8_t>& out_;
};

// Reads fields in order; the first failure (short payload, corrupt count) is recorded and every
// later read yields zeros, so that decoding garbage costs no exception per field (the fuzzer and
// a noisy line); Deserialize throws it once at the end.
class Ros1Reader {
 public:
  // `describe`: compose the error text on failure (false: only record that it failed, for callers
  // that do not read it: decoding garbage at fuzzing rates).
  Ros1Reader(std::span<const uint8_t> in, std::string_view type, bool describe = true)
      : in_(in), type_(type), describe_(describe) {}

  template <class T>
  void operator()(const char* name, T& v) {
    field_ = name;
    Get(v);
  }

  template <class T>
  void Get(T& v) {
    if constexpr (std::is_arithmetic_v<T>) {
      if (!Need(sizeof(T))) return;
      std::memcpy(&v, in_.data() + pos_, sizeof(T));
      pos_ += sizeof(T);
    } else if constexpr (std::is_same_v<T, Ros1Time>) {
      Get(v.sec);
      Get(v.nsec);
    } else if constexpr (std::is_same_v<T, std::string>) {
      uint32_t n = 0;
      Get(n);
      if (!Need(n)) return;
      v.assign(reinterpret_cast<const char*>(in_.data() + pos_), n);
      pos_ += n;
    } else if constexpr (Ros1Message<T>) {
      const char* outer = field_;
      T::Visit(v, *this);
      field_ = outer;
    } else {
      GetContainer(v);
    }
  }

  size_t remaining() const { return in_.size() - pos_; }
  size_t position() const { return pos_; }
  bool failed() const { return failed_; }
  const std::string& error() const { return error_; }

 private:
  template <class E, size_t N>
  void GetContainer(std::array<E, N>& a) {
    for (auto& e : a) Get(e);
  }
  template <class E>
  void GetContainer(std::vector<E>& a) {
    uint32_t n = 0;
    Get(n);
    // Every element takes at least one byte: a count beyond the payload is corrupt, and must not
    // become a huge allocation.
    if (n > remaining())
      return Fail([&] {
        return "array count " + std::to_string(n) + " exceeds the " + std::to_string(remaining()) + " bytes left";
      });
    a.resize(n);
    for (auto& e : a) Get(e);
  }
  bool Need(size_t n) {
    if (failed()) return false;
    if (n > remaining())
      Fail([&] { return "needs " + std::to_string(n) + " bytes, " + std::to_string(remaining()) + " left"; });
    return !failed();
  }
  template <class What>
  void Fail(What what) {
    if (failed()) return;
    failed_ = true;
    if (describe_)
      error_ = std::string(type_) + ": field '" + (field_ ? field_ : "?") + "' at byte " + std::to_string(pos_) + ": " +
               what();
    pos_ = in_.size();  // nothing more is read
  }
  std::span<const uint8_t> in_;
  std::string_view type_;
  size_t pos_ = 0;
  const char* field_ = nullptr;
  bool describe_ = true, failed_ = false;
  std::string error_;
};

template <Ros1Message T>
std::vector<uint8_t> Serialize(const T& m) {
  std::vector<uint8_t> out;
  Ros1Writer w(out);
  T::Visit(m, w);
  return out;
}

// std::nullopt with the reason in `error` when the payload is short, or longer than the type's
// serialization; no exception (decoding garbage is the normal case for the fuzzer).
template <Ros1Message T>
std::optional<T> TryDeserialize(std::span<const uint8_t> payload, std::string* error) {
  T m{};
  Ros1Reader r(payload, T::kType, error != nullptr);
  T::Visit(m, r);
  if (r.failed()) {
    if (error) *error = r.error();
    return std::nullopt;
  }
  if (r.remaining() != 0) {
    if (error) {
      *error = std::string(T::kType) + ": " + std::to_string(r.remaining()) +
               " trailing bytes after the last field (payload of " + std::to_string(payload.size()) + " bytes)";
    }
    return std::nullopt;
  }
  return m;
}

// Throws DecodeError when the payload is short, or longer than the type's serialization.
template <Ros1Message T>
T Deserialize(std::span<const uint8_t> payload) {
  std::string error;
  auto m = TryDeserialize<T>(payload, &error);
  if (!m) throw DecodeError(error);
  return std::move(*m);
}

}  // namespace delta::spinal
