#pragma once
// The QoS registry: one place that turns a topic class into reader and writer QoS, so that
// components and tools always match.
#include <memory>
#include <optional>

#include <dds/dds.h>

#include "delta/msg/topics.hpp"
#include "delta/runtime/time.hpp"

namespace delta::runtime {

using msg::QosClass;

struct QosDeleter {
  void operator()(dds_qos_t* q) const { dds_delete_qos(q); }
};
using QosPtr = std::unique_ptr<dds_qos_t, QosDeleter>;

// Heartbeats are published every kHeartbeatPeriod; a component whose last heartbeat is older
// than kHeartbeatLease is dead (also the AUTOMATIC liveliness lease of the heartbeat writers).
inline constexpr Duration kHeartbeatPeriod = std::chrono::milliseconds(50);
inline constexpr Duration kHeartbeatLease = std::chrono::milliseconds(250);

// Offered deadline of stream/command writers; requested deadlines must be at least this.
inline constexpr Duration kMinReaderDeadline = std::chrono::milliseconds(5);

struct ReaderOptions {
  std::optional<Duration> deadline;  // requested deadline (streams, commands)
  int depth = 0;                     // history depth; 0 = the class default
};

QosPtr WriterQos(QosClass c);
QosPtr ReaderQos(QosClass c, const ReaderOptions& options = {});
QosPtr PartitionQos(const std::string& partition);  // for publisher/subscriber; null when empty

}  // namespace delta::runtime
