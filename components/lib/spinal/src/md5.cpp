#include "delta/spinal/md5.hpp"

#include <cstdio>
#include <set>
#include <sstream>
#include <stdexcept>

#include <openssl/evp.h>

#include "delta/spinal/ros_msgs.hpp"
#include "delta/spinal/spinal_msgs.hpp"

namespace delta::spinal {

namespace {

template <class T>
MessageTypeInfo Info() {
  if constexpr (requires { T::kVariant; }) {
    return {T::kType, T::kVariant, T::kDefinition};
  } else {
    return {T::kType, "", T::kDefinition};
  }
}

bool IsBuiltin(std::string_view base) {
  static const std::set<std::string_view> kBuiltins = {"bool",   "int8",     "uint8",  "int16",   "uint16",  "int32",
                                                       "uint32", "int64",    "uint64", "float32", "float64", "string",
                                                       "time",   "duration", "char",   "byte"};
  return kBuiltins.count(base) > 0;
}

}  // namespace

const std::vector<MessageTypeInfo>& AllMessageTypes() {
  static const std::vector<MessageTypeInfo> kAll = {Info<FourAxisCommand>(),
                                                    Info<ImuDelta>(),
                                                    Info<ImuMaster>(),
                                                    Info<RollPitchYawTerm>(),
                                                    Info<RollPitchYawTerms>(),
                                                    Info<TorqueAllocationMatrixInv>(),
                                                    Info<Vector3Int16>(),
                                                    Info<DesireCoordDelta>(),
                                                    Info<DesireCoordMaster>(),
                                                    Info<PwmInfo>(),
                                                    Info<MotorInfo>(),
                                                    Info<UavInfo>(),
                                                    Info<FlightConfigCmd>(),
                                                    Info<ServoState>(),
                                                    Info<ServoStates>(),
                                                    Info<ServoControlCmd>(),
                                                    Info<ServoTorqueCmd>(),
                                                    Info<ServoTorqueStates>(),
                                                    Info<Pwms>(),
                                                    Info<Header>(),
                                                    Info<UInt8>(),
                                                    Info<Float32>(),
                                                    Info<Time>(),
                                                    Info<Vector3>(),
                                                    Info<Vector3Stamped>(),
                                                    Info<TopicInfo>(),
                                                    Info<Log>()};
  return kAll;
}

std::string Md5Hex(std::string_view text) {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int len = 0;
  if (EVP_Digest(text.data(), text.size(), digest, &len, EVP_md5(), nullptr) != 1)
    throw std::runtime_error("EVP_Digest(md5) failed");
  std::string hex;
  char b[3];
  for (unsigned int i = 0; i < len; ++i) {
    std::snprintf(b, sizeof b, "%02x", digest[i]);
    hex += b;
  }
  return hex;
}

std::string Ros1Md5(std::string_view definition) {
  std::istringstream in{std::string(definition)};
  std::string line, text;
  while (std::getline(in, line)) {
    const auto sp = line.find(' ');
    if (sp == std::string::npos) throw std::invalid_argument("malformed definition line '" + line + "'");
    const std::string type = line.substr(0, sp);
    std::string base = type.substr(0, type.find('['));
    std::string out = line;
    if (!IsBuiltin(base) && line.find('=') == std::string::npos) {
      if (base == "Header") base = "std_msgs/Header";
      const MessageTypeInfo* nested = nullptr;
      for (const auto& t : AllMessageTypes()) {
        if (t.type == base) nested = &t;
      }
      if (!nested) throw std::invalid_argument("unknown nested message type '" + base + "'");
      out = Ros1Md5(nested->definition) + line.substr(sp);
    }
    text += (text.empty() ? "" : "\n") + out;
  }
  return Md5Hex(text);
}

}  // namespace delta::spinal
