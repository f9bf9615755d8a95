// Golden values: samples of the spinal messages serialized with genpy, md5sums computed by
// genmsg (ROS 1 Noetic). Our serializer and our md5 computation must reproduce them.
#include <map>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "delta/spinal/md5.hpp"
#include "delta/spinal/ros_msgs.hpp"
#include "delta/spinal/spinal_msgs.hpp"

namespace delta::spinal {
namespace {

std::string Hex(const std::vector<uint8_t>& b) {
  std::string s;
  char buf[3];
  for (uint8_t x : b) {
    std::snprintf(buf, sizeof buf, "%02x", x);
    s += buf;
  }
  return s;
}

std::vector<uint8_t> Bytes(std::string_view hex) {
  std::vector<uint8_t> b;
  for (size_t i = 0; i + 1 < hex.size(); i += 2)
    b.push_back(static_cast<uint8_t>(std::stoi(std::string(hex.substr(i, 2)), nullptr, 16)));
  return b;
}

// Serialises the sample, compares with the reference bytes, decodes them back and re-encodes.
template <class T>
void ExpectWire(const T& sample, std::string_view hex, std::string_view md5) {
  SCOPED_TRACE(std::string(T::kType));
  EXPECT_EQ(Hex(Serialize(sample)), hex);
  const T back = Deserialize<T>(Bytes(hex));
  EXPECT_EQ(Hex(Serialize(back)), hex);
  EXPECT_EQ(Md5Of<T>(), md5);
}

constexpr Ros1Time kStamp{100, 500000000};

TEST(SpinalMessagesTest, SpinalTypesMatchReferenceBytesAndMd5) {
  ExpectWire(FourAxisCommand{{0.5f, -0.25f, 1.0f}, {1.5f, 2.0f, 2.5f}},
             "0000003f000080be0000803f030000000000c03f0000004000002040", "058c4b50fedc70ca5454fb118cb70947");
  ExpectWire(ImuMaster{kStamp, {0, 0, 9.75f}, {0.125f, -0.25f, 0.5f}, {0.25f, 0, -0.5f}, {0, 0, 0, 1}},
             "640000000065cd1d000000000000000000001c410000003e000080be0000003f0000803e00000000000000bf00000000000000000"
             "00000000000803f",
             "ae078a6cf2a27bba55c15c4ea83c6817");
  ExpectWire(ImuDelta{kStamp, {0, 0, 9.75f}, {0.125f, -0.25f, 0.5f}, {0.25f, 0, -0.5f}, {0, 0, 9.75f}},
             "640000000065cd1d000000000000000000001c410000003e000080be0000003f0000803e00000000000000bf00000000000000000"
             "0001c41",
             "68b769ca85e5d9c44dbce51dc60e4be7");
  ExpectWire(RollPitchYawTerm{1, 2, 3, -1, -2, -3, 1000}, "010002000300fffffefffdffe803",
             "14a179f5309ca5bc435eceedda0bcca3");
  ExpectWire(RollPitchYawTerms{{RollPitchYawTerm{1000, 200, 300, 1000, 200, 300, -500}}},
             "01000000e803c8002c01e803c8002c010cfe", "e02c97843dff2be50cd609663998aa9e");
  ExpectWire(TorqueAllocationMatrixInv{{Vector3Int16{100, -200, 300}, Vector3Int16{-1, 0, 32767}}},
             "02000000640038ff2c01ffff0000ff7f", "048fbe8a4e819a7453eec7556fbdc879");
  ExpectWire(Vector3Int16{1, -2, 300}, "0100feff2c01", "85729383565f7e059d4a213b3db1317b");
  ExpectWire(DesireCoordMaster{0.125f, -0.25f, 1.5f}, "0000003e000080be0000c03f", "c66f4de7f99199dd8e863fffbef112ad");
  ExpectWire(DesireCoordDelta{0.125f, -0.25f, 1.5f, 0}, "0000003e000080be0000c03f00",
             "6ccf1a68453182818d4a1d0d5013bd0d");
  ExpectWire(PwmInfo{0.5f, 0.9375f, 0.0f, 5.0f, 1, {MotorInfo{25.0f, 30.0f, {0, 1, 0.5f, 0.25f, 0.125f}}}},
             "0000003f0000703f000000000000a04001010000000000c8410000f041000000000000803f0000003f0000803e0000003e",
             "eec31372c8b2144723787801d78deb56");
  ExpectWire(MotorInfo{25.0f, 30.0f, {0, 1, 0.5f, 0.25f, 0.125f}},
             "0000c8410000f041000000000000803f0000003f0000803e0000003e", "b35f31955ac7841cc3d42390c4224ee5");
  ExpectWire(UavInfo{3, 0, 2}, "030002", "9df05674c34b7ea4b3399195c6c615ca");
  ExpectWire(FlightConfigCmd{FlightConfigCmd::kIntegrationOn}, "a0", "34283d92c354f6d8be30da642018650f");
  ExpectWire(ServoState{1, -1000, 40, -5, 0}, "0118fc28fbff00", "8bb74606b2a7f0d9c5d2efdff5bd8fa0");
  ExpectWire(ServoStates{kStamp, {ServoState{0, 2048, 35, 10, 0}, ServoState{1, -1000, 40, -5, 4}}},
             "640000000065cd1d02000000000008230a00000118fc28fbff04", "8ab23ee17ec1578fba9ec2244276b0ef");
  ExpectWire(ServoControlCmd{{0, 1}, {2048, -1000}}, "02000000000102000000000818fc",
             "7b019fc22cfaf6e7fcb8bd9471a1cbba");
  ExpectWire(ServoTorqueCmd{{0, 1, 2}, {1, 1, 0}}, "0300000000010203000000010100", "3bf69950d8290f79f2ce423f967a9338");
  ExpectWire(ServoTorqueStates{{1, 0, 1}}, "03000000010001", "a690708f2dc38a03d93a1e5fa2b4ae3d");
  ExpectWire(Pwms{{1000, 1500, 2000}}, "03000000e803dc05d007", "2c8c334b8b8efa66767058af395f7c74");
}

TEST(SpinalMessagesTest, RosTypesMatchReferenceBytesAndMd5) {
  ExpectWire(Header{7, kStamp, "fc"}, "07000000640000000065cd1d020000006663", "2176decaecbce78abc3b96ef049fabed");
  ExpectWire(UInt8{160}, "a0", "7c8164229e7d2c17eb95e9231617fdee");
  ExpectWire(Float32{24.5f}, "0000c441", "73fcbf46b49191e672908e50842a83d4");
  ExpectWire(Time{Ros1Time{1700000000, 123456789}}, "00f1536515cd5b07", "cd7166c74c552c311fbcc2fe5a7bc289");
  ExpectWire(Vector3{1.0, -2.0, 0.5}, "000000000000f03f00000000000000c0000000000000e03f",
             "4a842b65f413084dc2b10fb484ea7f17");
  ExpectWire(Vector3Stamped{Header{7, kStamp, "fc"}, Vector3{1.0, -2.0, 0.5}},
             "07000000640000000065cd1d020000006663000000000000f03f00000000000000c0000000000000e03f",
             "7b324c7325e683bf02a9b14b01090ec7");
  ExpectWire(TopicInfo{150, "imu", "spinal/Imu", "ae078a6cf2a27bba55c15c4ea83c6817", 1024},
             "960003000000696d750a0000007370696e616c2f496d7520000000616530373861366366326132376262613535633135633465613"
             "833633638313700040000",
             "0ad51f88fc44892f8c10684077646005");
  ExpectWire(Log{2, "hello"}, "020500000068656c6c6f", "11abd731c25933261cd6183bd12d6295");
}

TEST(SpinalMessagesTest, EveryCataloguedTypeHasAnMd5AndVariantsDiffer) {
  std::map<std::string, std::string> seen;
  for (const auto& t : AllMessageTypes()) {
    const std::string md5 = Ros1Md5(t.definition);
    EXPECT_EQ(md5.size(), 32u);
    const std::string key = std::string(t.type) + "/" + std::string(t.variant);
    EXPECT_TRUE(seen.emplace(key, md5).second) << key;
  }
  EXPECT_NE(Md5Of<ImuMaster>(), Md5Of<ImuDelta>());
  EXPECT_EQ(AllMessageTypes().size(), 27u);
}

TEST(SpinalMessagesTest, TruncatedAndOverlongPayloadsAreRejectedWithFieldAndOffset) {
  auto bytes = Bytes("0000003f000080be0000803f030000000000c03f0000004000002040");
  bytes.pop_back();
  try {
    Deserialize<FourAxisCommand>(bytes);
    FAIL() << "truncated payload accepted";
  } catch (const DecodeError& e) {
    EXPECT_THAT(e.what(),
                ::testing::HasSubstr("spinal/FourAxisCommand: field 'base_thrust' at byte 24: needs 4 bytes, 3 left"));
  }
  auto longer = Bytes("a0ff");
  EXPECT_THROW(Deserialize<FlightConfigCmd>(longer), DecodeError);
  // A corrupt count must not allocate gigabytes.
  auto bad_count = Bytes("ffffff7f");
  try {
    Deserialize<Pwms>(bad_count);
    FAIL();
  } catch (const DecodeError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("array count 2147483647 exceeds"));
  }
}

}  // namespace
}  // namespace delta::spinal

#include "delta/spinal/fixed_point.hpp"

namespace delta::spinal {
namespace {

TEST(FixedPointTest, EncodesMilliUnitsAndRefusesOverflowByName) {
  std::string error;
  EXPECT_EQ(ToMilli(1.5, "x", &error), std::optional<int16_t>(1500));
  EXPECT_EQ(ToMilli(-32.768, "x", &error), std::optional<int16_t>(-32768));
  EXPECT_EQ(ToMilli(32.8, "tam_inv[1][2]", &error), std::nullopt);
  EXPECT_EQ(error, "tam_inv[1][2] = 32.800000 does not fit int16 x 1000 (limit +-32.767)");
  EXPECT_EQ(ToMilli(NAN, "g", &error), std::nullopt);
}

}  // namespace
}  // namespace delta::spinal
