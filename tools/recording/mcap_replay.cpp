#include "mcap_replay.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <map>
#include <thread>

#include "cdr_sample.hpp"
#include "delta/runtime/error.hpp"
#include "delta/runtime/qos.hpp"

namespace delta::recording {

struct McapReplay::Entry {
  size_t topic;  // index into published_
  uint64_t log_time_ns;
  std::span<const uint8_t> cdr;  // in the mapped file or the caller's contents
  size_t index;                  // in the file's message order, for errors
};

namespace {

// One sample of a DELTA type, decoded into again and again (its contents freed in between).
class Sample {
 public:
  explicit Sample(const dds_topic_descriptor_t& d)
      : desc_(&d),
        words_((d.m_size + sizeof(std::max_align_t) - 1) / sizeof(std::max_align_t)),
        data_(std::make_unique<std::max_align_t[]>(words_)) {}
  Sample(Sample&&) = default;
  ~Sample() {
    if (data_) dds_sample_free(data_.get(), desc_, DDS_FREE_CONTENTS);
  }
  bool Decode(std::span<const uint8_t> cdr, std::string* why) {
    dds_sample_free(data_.get(), desc_, DDS_FREE_CONTENTS);
    std::memset(data_.get(), 0, words_ * sizeof(std::max_align_t));
    return DecodeCdr(*desc_, cdr, data_.get(), why);
  }
  const void* get() const { return data_.get(); }

 private:
  const dds_topic_descriptor_t* desc_;
  size_t words_;
  std::unique_ptr<std::max_align_t[]> data_;
};

TopicSpec SpecOf(const McapContents& c, const McapChannelInfo& ch) {
  if (const auto* t = msg::FindTopic(ch.topic)) return {ch.topic, std::string(t->type), t->qos};
  const auto s = c.schemas.find(ch.schema_id);
  TopicSpec spec{ch.topic, s == c.schemas.end() ? "" : s->second.name, msg::QosClass::kStream};
  const auto q = ch.metadata.find("qos");
  for (auto k : {msg::QosClass::kStream, msg::QosClass::kCommand, msg::QosClass::kRequest, msg::QosClass::kLatched,
                 msg::QosClass::kHeartbeat}) {
    if (q != ch.metadata.end() && q->second == msg::QosClassName(k)) spec.qos = k;
  }
  return spec;
}

void CheckChannel(const McapContents& c, const McapChannelInfo& ch, const TopicSpec& spec) {
  const std::string where = "channel " + std::to_string(ch.id) + " ('" + ch.topic + "')";
  const auto s = c.schemas.find(ch.schema_id);
  if (ch.message_encoding != "cdr" || s == c.schemas.end() || s->second.encoding != "omgidl") {
    throw runtime::ConfigError(where + " is '" + ch.message_encoding + "' with schema encoding '" +
                               (s == c.schemas.end() ? std::string("none") : s->second.encoding) +
                               "'; delta replay publishes cdr messages with omgidl schemas only");
  }
  if (!DescriptorOf(spec.type) || s->second.name != spec.type) {
    throw runtime::ConfigError(where + " has type '" + s->second.name + "', not the DELTA type of that topic ('" +
                               spec.type + "')");
  }
}

}  // namespace

McapReplay::McapReplay(const std::string& path, const ReplayOptions& options)
    : rate_(options.rate), start_delay_s_(options.start_delay_s), file_(std::make_unique<McapFile>(path)) {
  // Twice over the mapping: the channels first (a selection names topics of the whole file),
  // then the messages.
  const McapContents header = ScanMcap(*file_, [](const McapMessageView&) {});
  complete_ = header.complete;
  truncation_ = header.truncation;
  Select(header, options);
  Index([this](const McapMessageSink& sink) { ScanMcap(*file_, sink); });
}

McapReplay::McapReplay(const McapContents& contents, const ReplayOptions& options)
    : rate_(options.rate), start_delay_s_(options.start_delay_s) {
  complete_ = contents.complete;
  truncation_ = contents.truncation;
  Select(contents, options);
  Index([&contents](const McapMessageSink& sink) {
    for (const auto& m : contents.messages) sink({m.channel_id, m.sequence, m.log_time_ns, m.publish_time_ns, m.data});
  });
}

void McapReplay::Select(const McapContents& contents, const ReplayOptions& options) {
  if (!(options.rate > 0) || !std::isfinite(options.rate)) {
    throw runtime::ConfigError("--rate " + std::to_string(options.rate) + " must be a positive number");
  }
  for (const auto& [id, ch] : contents.channels) {
    const TopicSpec spec = SpecOf(contents, ch);
    if (!options.topics.empty() &&
        std::find(options.topics.begin(), options.topics.end(), ch.topic) == options.topics.end())
      continue;
    CheckChannel(contents, ch, spec);
    if (IsCommandTopic(spec) && !options.include_commands) {
      skipped_.push_back(spec);
      continue;
    }
    topic_of_[id] = published_.size();
    published_.push_back(spec);
  }
  for (const auto& want : options.topics) {
    const bool found = std::any_of(contents.channels.begin(), contents.channels.end(),
                                   [&](const auto& c) { return c.second.topic == want; });
    if (!found) throw runtime::ConfigError("topic '" + want + "' is not in the recording");
  }
}

void McapReplay::Index(const MessageWalk& walk) {
  std::vector<Sample> scratch;
  for (const auto& spec : published_) scratch.emplace_back(*DescriptorOf(spec.type));
  size_t i = 0;
  walk([&](const McapMessageView& m) {
    const size_t index = i++;
    const auto t = topic_of_.find(m.channel_id);
    if (t == topic_of_.end()) return;
    std::string why;
    if (!scratch[t->second].Decode(m.data, &why)) {
      throw runtime::ConfigError("message " + std::to_string(index) + " (channel '" + published_[t->second].name +
                                 "', sequence " + std::to_string(m.sequence) + "): " + why + "; nothing was published");
    }
    messages_.push_back({t->second, m.log_time_ns, m.data, index});
  });
  std::stable_sort(messages_.begin(), messages_.end(),
                   [](const Entry& a, const Entry& b) { return a.log_time_ns < b.log_time_ns; });
}

McapReplay::~McapReplay() = default;

size_t McapReplay::message_count() const { return messages_.size(); }

size_t McapReplay::Run(runtime::Participant& p, const std::function<bool()>& stop) {
  std::vector<runtime::Entity> writers;
  for (const auto& spec : published_) {
    auto qos = runtime::WriterQos(spec.qos);
    writers.emplace_back(runtime::CheckDds(
        dds_create_writer(p.publisher(), p.Topic(spec.name, DescriptorOf(spec.type)), qos.get(), nullptr),
        "creating the replay writer on '" + spec.name + "'"));
  }
  if (messages_.empty()) return 0;
  const auto t0 = std::chrono::steady_clock::now() +
                  std::chrono::nanoseconds(static_cast<int64_t>(std::max(0.0, start_delay_s_) * 1e9));
  std::vector<Sample> samples;
  for (const auto& spec : published_) samples.emplace_back(*DescriptorOf(spec.type));
  const uint64_t first = messages_.front().log_time_ns;
  size_t written = 0;
  for (const auto& m : messages_) {
    if (stop()) break;
    std::string why;
    // Checked when indexed; a file changed under the mapping since then is refused here.
    if (!samples[m.topic].Decode(m.cdr, &why))
      throw runtime::ConfigError("message " + std::to_string(m.index) + " changed since it was checked: " + why);
    const auto due =
        t0 + std::chrono::nanoseconds(static_cast<int64_t>(static_cast<double>(m.log_time_ns - first) / rate_));
    std::this_thread::sleep_until(due);
    runtime::CheckDds(dds_write(writers[m.topic].get(), samples[m.topic].get()),
                      "replaying on '" + published_[m.topic].name + "'");
    ++written;
  }
  return written;
}

}  // namespace delta::recording
