#include "delta/runtime/qos.hpp"

#include <string>

namespace delta::runtime {

namespace {

QosPtr Base(QosClass c, int depth_override) {
  QosPtr q(dds_create_qos());
  switch (c) {
    case QosClass::kStream:
    case QosClass::kCommand:
      dds_qset_reliability(q.get(), DDS_RELIABILITY_BEST_EFFORT, 0);
      dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, depth_override > 0 ? depth_override : 1);
      dds_qset_durability(q.get(), DDS_DURABILITY_VOLATILE);
      break;
    case QosClass::kRequest:
      dds_qset_reliability(q.get(), DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
      dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, depth_override > 0 ? depth_override : 32);
      dds_qset_durability(q.get(), DDS_DURABILITY_VOLATILE);
      break;
    case QosClass::kLatched:
      dds_qset_reliability(q.get(), DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
      dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, depth_override > 0 ? depth_override : 1);
      dds_qset_durability(q.get(), DDS_DURABILITY_TRANSIENT_LOCAL);
      break;
    case QosClass::kHeartbeat:
      dds_qset_reliability(q.get(), DDS_RELIABILITY_BEST_EFFORT, 0);
      dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, 1);
      dds_qset_durability(q.get(), DDS_DURABILITY_VOLATILE);
      dds_qset_liveliness(q.get(), DDS_LIVELINESS_AUTOMATIC, kHeartbeatLease.count());
      break;
  }
  return q;
}

}  // namespace

QosPtr WriterQos(QosClass c) { return Base(c, 0); }

QosPtr ReaderQos(QosClass c, const ReaderOptions& o) { return Base(c, o.depth); }

QosPtr PartitionQos(const std::string& partition) {
  if (partition.empty()) return nullptr;
  QosPtr q(dds_create_qos());
  const char* parts[] = {partition.c_str()};
  dds_qset_partition(q.get(), 1, parts);
  return q;
}

}  // namespace delta::runtime
