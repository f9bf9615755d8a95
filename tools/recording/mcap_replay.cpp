#include "mcap_replay.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <thread>

#include "cdr_sample.hpp"
#include "delta/runtime/error.hpp"
#include "delta/runtime/qos.hpp"

namespace delta::recording {

struct McapReplay::Decoded {
  size_t topic;  // index into published_
  uint64_t log_time_ns;
  std::unique_ptr<std::max_align_t[]> sample;
};

namespace {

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

McapReplay::McapReplay(const McapContents& contents, const ReplayOptions& options)
    : rate_(options.rate), start_delay_s_(options.start_delay_s) {
  if (!(options.rate > 0) || !std::isfinite(options.rate)) {
    throw runtime::ConfigError("--rate " + std::to_string(options.rate) + " must be a positive number");
  }
  std::map<uint16_t, size_t> topic_of;  // channel -> index in published_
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
    topic_of[id] = published_.size();
    published_.push_back(spec);
  }
  for (const auto& want : options.topics) {
    const bool found = std::any_of(contents.channels.begin(), contents.channels.end(),
                                   [&](const auto& c) { return c.second.topic == want; });
    if (!found) throw runtime::ConfigError("topic '" + want + "' is not in the recording");
  }
  for (size_t i = 0; i < contents.messages.size(); ++i) {
    const auto& m = contents.messages[i];
    const auto t = topic_of.find(m.channel_id);
    if (t == topic_of.end()) continue;
    const auto* desc = DescriptorOf(published_[t->second].type);
    const size_t words = (desc->m_size + sizeof(std::max_align_t) - 1) / sizeof(std::max_align_t);
    Decoded d{t->second, m.log_time_ns, std::make_unique<std::max_align_t[]>(words)};
    std::string why;
    if (!DecodeCdr(*desc, m.data, d.sample.get(), &why)) {
      throw runtime::ConfigError("message " + std::to_string(i) + " (channel '" + published_[t->second].name +
                                 "', sequence " + std::to_string(m.sequence) + "): " + why + "; nothing was published");
    }
    messages_.push_back(std::move(d));
  }
  std::stable_sort(messages_.begin(), messages_.end(),
                   [](const Decoded& a, const Decoded& b) { return a.log_time_ns < b.log_time_ns; });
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
  const uint64_t first = messages_.front().log_time_ns;
  size_t written = 0;
  for (const auto& m : messages_) {
    if (stop()) break;
    const auto due =
        t0 + std::chrono::nanoseconds(static_cast<int64_t>(static_cast<double>(m.log_time_ns - first) / rate_));
    std::this_thread::sleep_until(due);
    runtime::CheckDds(dds_write(writers[m.topic].get(), m.sample.get()),
                      "replaying on '" + published_[m.topic].name + "'");
    ++written;
  }
  return written;
}

}  // namespace delta::recording
