#pragma once
// What is on the bus: publications seen through DDS discovery, and the type and QoS class of a
// topic (the registry first, then discovery) for the verbs that subscribe by name.
#include <chrono>
#include <string>
#include <vector>

#include "delta/msg/topics.hpp"
#include "delta/runtime/participant.hpp"

namespace delta::tools {

struct Endpoint {
  std::string topic, type, participant;
};

// Publications seen on the builtin DCPSPublication topic within `wait`.
std::vector<Endpoint> DiscoverPublications(runtime::Participant& p, std::chrono::milliseconds wait);

// The type of `topic` and its QoS class (kStream when only discovery knows it); throws
// runtime::ConfigError naming the topic and the domain when neither knows it.
std::string TypeOf(runtime::Participant& p, const std::string& topic, msg::QosClass* qos);

}  // namespace delta::tools
