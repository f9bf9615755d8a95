#pragma once
// Typed writer and reader for idlc-generated message types.
#include <algorithm>
#include <string>
#include <string_view>
#include <vector>

#include "delta/msg/messages.hpp"
#include "delta/runtime/error.hpp"
#include "delta/runtime/participant.hpp"
#include "delta/runtime/qos.hpp"

namespace delta::runtime {

template <class T>
class Writer {
 public:
  Writer() = default;
  Writer(Participant& p, std::string_view topic, QosClass c) : topic_(topic) {
    auto qos = WriterQos(c);
    dds_entity_t t = p.Topic(topic_, msg::MsgTraits<T>::descriptor());
    writer_ = Entity(
        CheckDds(dds_create_writer(p.publisher(), t, qos.get(), nullptr), "creating writer on '" + topic_ + "'"));
  }
  void Write(const T& sample) const { CheckDds(dds_write(writer_.get(), &sample), "writing '" + topic_ + "'"); }
  // Number of matched readers (0 until discovery completed).
  uint32_t matched() const {
    dds_publication_matched_status_t st{};
    CheckDds(dds_get_publication_matched_status(writer_.get(), &st), "matched status of '" + topic_ + "'");
    return st.current_count;
  }
  dds_entity_t handle() const { return writer_.get(); }
  const std::string& topic() const { return topic_; }

 private:
  std::string topic_;
  Entity writer_;
};

// A received sample with the metadata the executor needs.
template <class T>
struct Received {
  T value{};
  dds_instance_handle_t publication = 0;
  dds_time_t source_time = 0;
};

template <class T>
class Reader {
 public:
  Reader() = default;
  Reader(Participant& p, std::string_view topic, QosClass c, const ReaderOptions& o = {}) : topic_(topic) {
    auto qos = ReaderQos(c, o);
    dds_entity_t t = p.Topic(topic_, msg::MsgTraits<T>::descriptor());
    reader_ = Entity(
        CheckDds(dds_create_reader(p.subscriber(), t, qos.get(), nullptr), "creating reader on '" + topic_ + "'"));
  }
  // Appends up to `max` valid samples to `out`; returns how many were appended.
  size_t Take(std::vector<Received<T>>& out, size_t max) const {
    constexpr size_t kBatch = 16;
    void* ptrs[kBatch];
    dds_sample_info_t infos[kBatch];
    T buf[kBatch];
    size_t n_out = 0;
    while (n_out < max) {
      for (size_t i = 0; i < kBatch; ++i) ptrs[i] = &buf[i];
      const size_t want = std::min(kBatch, max - n_out);
      dds_return_t n = CheckDds(dds_take(reader_.get(), ptrs, infos, want, static_cast<uint32_t>(want)),
                                "taking from '" + topic_ + "'");
      for (dds_return_t i = 0; i < n; ++i) {
        if (!infos[i].valid_data) continue;
        out.push_back(Received<T>{buf[i], infos[i].publication_handle, infos[i].source_timestamp});
        ++n_out;
      }
      if (static_cast<size_t>(n) < want) break;
    }
    return n_out;
  }
  // Convenience: the newest valid sample, if any arrived since the last take.
  bool TakeLatest(T& out) const {
    std::vector<Received<T>> v;
    size_t n = Take(v, 1024);
    if (n == 0) return false;
    out = v[n - 1].value;
    return true;
  }
  uint32_t matched() const {
    dds_subscription_matched_status_t st{};
    CheckDds(dds_get_subscription_matched_status(reader_.get(), &st), "matched status of '" + topic_ + "'");
    return st.current_count;
  }
  dds_entity_t handle() const { return reader_.get(); }
  const std::string& topic() const { return topic_; }

 private:
  std::string topic_;
  Entity reader_;
};

}  // namespace delta::runtime
