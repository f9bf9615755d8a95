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

// No DDS deadline QoS: a writer offering one arms a timer per instance that fires at every
// missed period (a 5 ms offer cost the flight stack ~2,800 timer wake-ups per second). Staleness
// is the input's max_age, checked by the executor; a silent process by the liveness monitor.
struct ReaderOptions {
  int depth = 0;  // history depth; 0 = the class default
};

QosPtr WriterQos(QosClass c);
QosPtr ReaderQos(QosClass c, const ReaderOptions& options = {});
QosPtr PartitionQos(const std::string& partition);  // for publisher/subscriber; null when empty

}  // namespace delta::runtime
