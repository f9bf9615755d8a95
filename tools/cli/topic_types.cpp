#include "topic_types.hpp"

#include <thread>

#include "delta/runtime/error.hpp"

namespace delta::tools {

// Publications seen on the builtin DCPSPublication topic within `wait`.
std::vector<Endpoint> DiscoverPublications(runtime::Participant& p, std::chrono::milliseconds wait) {
  dds_entity_t r = runtime::CheckDds(dds_create_reader(p.handle(), DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr),
                                     "creating builtin publication reader");
  runtime::Entity owner(r);
  std::this_thread::sleep_for(wait);
  std::vector<Endpoint> out;
  void* ptrs[64] = {nullptr};
  dds_sample_info_t infos[64];
  for (;;) {
    dds_return_t n = runtime::CheckDds(dds_take(r, ptrs, infos, 64, 64), "reading builtin publications");
    for (dds_return_t i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      auto* e = static_cast<dds_builtintopic_endpoint_t*>(ptrs[i]);
      out.push_back({e->topic_name, e->type_name, ""});
    }
    dds_return_loan(r, ptrs, n);
    if (n < 64) break;
  }
  return out;
}

// Resolves the type of a topic: the registry first, then discovery.
std::string TypeOf(runtime::Participant& p, const std::string& topic, msg::QosClass* qos) {
  if (const auto* t = msg::FindTopic(topic)) {
    *qos = t->qos;
    return std::string(t->type);
  }
  *qos = msg::QosClass::kStream;
  for (const auto& e : DiscoverPublications(p, std::chrono::milliseconds(500))) {
    if (e.topic == topic) return e.type;
  }
  throw runtime::ConfigError("topic '" + topic + "' is neither registered nor published on domain " +
                             std::to_string(p.config().domain_id));
}

}  // namespace delta::tools
