#include "dds_recorder.hpp"

#include <dds/ddsi/ddsi_serdata.h>

#include "delta/msg/idl_text.hpp"
#include "delta/runtime/error.hpp"
#include "delta/runtime/qos.hpp"

namespace delta::recording {

namespace {

// Deep enough that a 1 kHz topic polled at 50 Hz loses nothing; the tools' reader classes
// otherwise (a best-effort reader matches every writer; latched history stays transient-local).
constexpr int kRecorderDepth = 4096;

msg::QosClass RecorderClass(msg::QosClass c) { return c == msg::QosClass::kCommand ? msg::QosClass::kStream : c; }

}  // namespace

DdsRecorder::DdsRecorder(runtime::Participant& p, const std::vector<TopicSpec>& topics, McapWriter& writer)
    : writer_(writer) {
  std::map<std::string, uint16_t> schema_of;
  for (const auto& spec : topics) {
    const auto* desc = DescriptorOf(spec.type);
    if (!desc) {
      throw runtime::ConfigError("topic '" + spec.name + "' has type '" + spec.type +
                                 "', which is not a DELTA message type: it cannot be recorded");
    }
    auto [it, added] = schema_of.try_emplace(spec.type, 0);
    if (added) it->second = writer_.AddSchema(spec.type, "omgidl", std::string(msg::IdlText()));
    const uint16_t channel =
        writer_.AddChannel(it->second, spec.name, "cdr", {{"qos", std::string(msg::QosClassName(spec.qos))}});
    auto qos = runtime::ReaderQos(RecorderClass(spec.qos), {.depth = kRecorderDepth});
    const dds_entity_t reader =
        runtime::CheckDds(dds_create_reader(p.subscriber(), p.Topic(spec.name, desc), qos.get(), nullptr),
                          "creating the recorder's reader on '" + spec.name + "'");
    readers_.emplace_back(reader);
    take_errors_.push_back("taking raw samples from '" + spec.name + "'");
    topics_.push_back({spec, channel, 0});
  }
}

size_t DdsRecorder::Poll(uint64_t log_time_ns) {
  constexpr uint32_t kBatch = 64;
  size_t total = 0;
  for (size_t i = 0; i < readers_.size(); ++i) {
    for (;;) {
      ddsi_serdata* samples[kBatch];
      dds_sample_info_t infos[kBatch];
      const dds_return_t n =
          runtime::CheckDds(dds_takecdr(readers_[i].get(), samples, kBatch, infos, DDS_ANY_STATE), take_errors_[i]);
      for (dds_return_t k = 0; k < n; ++k) {
        if (infos[k].valid_data) {
          scratch_.resize(ddsi_serdata_size(samples[k]));
          ddsi_serdata_to_ser(samples[k], 0, scratch_.size(), scratch_.data());
          auto& t = topics_[i];
          writer_.Write({t.channel_id, static_cast<uint32_t>(++t.count), log_time_ns,
                         static_cast<uint64_t>(infos[k].source_timestamp), scratch_});
          ++total;
        }
        ddsi_serdata_unref(samples[k]);
      }
      if (n < static_cast<dds_return_t>(kBatch)) break;
    }
  }
  return total;
}

}  // namespace delta::recording
