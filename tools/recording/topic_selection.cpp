#include "topic_selection.hpp"

#include "delta/msg/messages.hpp"

namespace delta::recording {

const dds_topic_descriptor_t* DescriptorOf(std::string_view type) {
  const dds_topic_descriptor_t* out = nullptr;
  msg::ForEachType([&]<class T>() {
    if (!out && msg::MsgTraits<T>::kName == type) out = msg::MsgTraits<T>::descriptor();
  });
  return out;
}

bool IsCommandTopic(const TopicSpec& t) {
  // The allocators' outputs are streams, but the supervisor forwards them to the board.
  return t.qos == msg::QosClass::kCommand || t.qos == msg::QosClass::kRequest ||
         t.type == msg::MsgTraits<msg::ActuatorCommand>::kName;
}

std::vector<TopicSpec> RegisteredTopics() {
  std::vector<TopicSpec> out;
  for (const auto& t : msg::KnownTopics()) out.push_back({std::string(t.name), std::string(t.type), t.qos});
  return out;
}

}  // namespace delta::recording
