// libFuzzer target for the Spinal frame decoder and message deserializers: arbitrary bytes,
// fed in chunks whose sizes come from the input, must never crash, hang or read out of bounds;
// every frame the decoder emits is decoded as each message type (errors are expected).
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "delta/spinal/frame.hpp"
#include "delta/spinal/ros_msgs.hpp"
#include "delta/spinal/spinal_msgs.hpp"

namespace {

template <class... T>
void TryAll(std::span<const uint8_t> payload) {
  // Errors are expected; what must not happen is a crash, a hang or an out-of-bounds read. One
  // payload in eight also composes the error text (the rest skip it: 6x the executions).
  std::string error;
  std::string* describe = payload.size() % 8 == 0 ? &error : nullptr;
  auto one = [&]<class M>() { (void)delta::spinal::TryDeserialize<M>(payload, describe); };
  (one.template operator()<T>(), ...);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace delta::spinal;
  FrameDecoder decoder(1024);
  std::vector<Frame> frames;
  size_t pos = 0;
  int64_t now = 0;
  while (pos < size) {
    const size_t chunk = 1 + data[pos] % 64;
    const size_t n = std::min(chunk, size - pos);
    decoder.Feed(std::span(data + pos, n), frames, delta::core::Time{now});
    now += 5'000'000 * (data[pos] & 0x7);  // ages partial frames now and then
    pos += n;
  }
  // The raw input as a payload of every type, too.
  frames.push_back(Frame{0, std::vector<uint8_t>(data, data + size)});
  for (const auto& f : frames) {
    TryAll<FourAxisCommand, ImuDelta, ImuMaster, RollPitchYawTerms, TorqueAllocationMatrixInv, DesireCoordDelta,
           DesireCoordMaster, PwmInfo, UavInfo, FlightConfigCmd, ServoStates, ServoControlCmd, ServoTorqueCmd,
           ServoTorqueStates, Pwms, Header, Time, Vector3Stamped, TopicInfo, Log>(f.payload);
  }
  return 0;
}
