#pragma once
// What a recorder or a replay works on: a topic, its IDL type and its QoS class, and which of them
// command the robot (never replayed unless asked).
#include <string>
#include <string_view>
#include <vector>

#include <dds/dds.h>

#include "delta/msg/topics.hpp"

namespace delta::recording {

struct TopicSpec {
  std::string name, type;
  msg::QosClass qos = msg::QosClass::kStream;
};

// The idlc descriptor of a DELTA type ("delta::msg::RobotState"), or null.
const dds_topic_descriptor_t* DescriptorOf(std::string_view type);

// Commands and requests make the robot (or the simulator's clock) move: mode requests, board
// and allocator commands, setpoints, teleop, end-effector targets, parameter and lockstep
// requests.
bool IsCommandTopic(const TopicSpec& t);

// Every registered topic, for --all.
std::vector<TopicSpec> RegisteredTopics();

}  // namespace delta::recording
