#pragma once
// The generic recorder: one raw reader per topic taking the CDR exactly as Cyclone delivers it
// (dds_takecdr), written unchanged into MCAP with encoding `cdr` and the IDL text as the
// `omgidl` schema of each type.
#include <cstdint>
#include <string>
#include <vector>

#include "delta/runtime/participant.hpp"
#include "mcap_writer.hpp"
#include "topic_selection.hpp"

namespace delta::recording {

struct RecordedTopic {
  TopicSpec spec;
  uint16_t channel_id = 0;
  uint64_t count = 0;
};

class DdsRecorder {
 public:
  // Throws runtime::ConfigError for a type that is not a DELTA type.
  DdsRecorder(runtime::Participant& p, const std::vector<TopicSpec>& topics, McapWriter& writer);
  // Moves every sample received since the last call into the writer with `log_time_ns` as its
  // log time (the source timestamp is the publish time); returns how many.
  size_t Poll(uint64_t log_time_ns);
  const std::vector<RecordedTopic>& topics() const { return topics_; }

 private:
  McapWriter& writer_;
  std::vector<RecordedTopic> topics_;
  std::vector<runtime::Entity> readers_;
  std::vector<std::string> take_errors_;  // per topic, built once: Poll runs at the recorder's rate
  std::vector<uint8_t> scratch_;
};

}  // namespace delta::recording
