#pragma once
// The ROS 1 standard and rosserial messages the Spinal link uses.
#include <string>
#include <string_view>

#include "delta/spinal/ros1_codec.hpp"

namespace delta::spinal {

struct Header {
  static constexpr std::string_view kType = "std_msgs/Header";
  static constexpr std::string_view kDefinition = "uint32 seq\ntime stamp\nstring frame_id";
  uint32_t seq = 0;
  Ros1Time stamp;
  std::string frame_id;
  template <class S, class V>
  static void Visit(S& s, V&& v) {
    v("seq", s.seq);
    v("stamp", s.stamp);
    v("frame_id", s.frame_id);
  }
};

struct UInt8 {
  static constexpr std::string_view kType = "std_msgs/UInt8";
  static constexpr std::string_view kDefinition = "uint8 data";
  uint8_t data = 0;
  template <class S, class V>
  static void Visit(S& s, V&& v) {
    v("data", s.data);
  }
};

struct Float32 {
  static constexpr std::string_view kType = "std_msgs/Float32";
  static constexpr std::string_view kDefinition = "float32 data";
  float data = 0;
  template <class S, class V>
  static void Visit(S& s, V&& v) {
    v("data", s.data);
  }
};

struct Time {
  static constexpr std::string_view kType = "std_msgs/Time";
  static constexpr std::string_view kDefinition = "time data";
  Ros1Time data;
  template <class S, class V>
  static void Visit(S& s, V&& v) {
    v("data", s.data);
  }
};

struct Vector3 {
  static constexpr std::string_view kType = "geometry_msgs/Vector3";
  static constexpr std::string_view kDefinition = "float64 x\nfloat64 y\nfloat64 z";
  double x = 0, y = 0, z = 0;
  template <class S, class V>
  static void Visit(S& s, V&& v) {
    v("x", s.x);
    v("y", s.y);
    v("z", s.z);
  }
};

struct Vector3Stamped {
  static constexpr std::string_view kType = "geometry_msgs/Vector3Stamped";
  static constexpr std::string_view kDefinition = "Header header\ngeometry_msgs/Vector3 vector";
  Header header;
  Vector3 vector;
  template <class S, class V>
  static void Visit(S& s, V&& v) {
    v("header", s.header);
    v("vector", s.vector);
  }
};

struct TopicInfo {
  static constexpr std::string_view kType = "rosserial_msgs/TopicInfo";
  static constexpr std::string_view kDefinition =
      "uint16 ID_PUBLISHER=0\nuint16 ID_SUBSCRIBER=1\nuint16 ID_SERVICE_SERVER=2\nuint16 ID_SERVICE_CLIENT=4\n"
      "uint16 ID_PARAMETER_REQUEST=6\nuint16 ID_LOG=7\nuint16 ID_TIME=10\nuint16 ID_TX_STOP=11\n"
      "uint16 topic_id\nstring topic_name\nstring message_type\nstring md5sum\nint32 buffer_size";
  static constexpr uint16_t kIdPublisher = 0, kIdSubscriber = 1, kIdServiceServer = 2, kIdServiceClient = 4,
                            kIdParameterRequest = 6, kIdLog = 7, kIdTime = 10, kIdTxStop = 11;
  uint16_t topic_id = 0;
  std::string topic_name, message_type, md5sum;
  int32_t buffer_size = 0;
  template <class S, class V>
  static void Visit(S& s, V&& v) {
    v("topic_id", s.topic_id);
    v("topic_name", s.topic_name);
    v("message_type", s.message_type);
    v("md5sum", s.md5sum);
    v("buffer_size", s.buffer_size);
  }
};

struct Log {
  static constexpr std::string_view kType = "rosserial_msgs/Log";
  static constexpr std::string_view kDefinition =
      "uint8 ROSDEBUG=0\nuint8 INFO=1\nuint8 WARN=2\nuint8 ERROR=3\nuint8 FATAL=4\nuint8 level\nstring msg";
  uint8_t level = 0;
  std::string msg;
  template <class S, class V>
  static void Visit(S& s, V&& v) {
    v("level", s.level);
    v("msg", s.msg);
  }
};

}  // namespace delta::spinal
