#pragma once
// Republishes a recording: every message decoded and checked before the first is published (a
// corrupt file publishes nothing), command topics left out unless asked for, the recorded spacing
// kept (scaled by the rate).
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "delta/runtime/participant.hpp"
#include "mcap_reader.hpp"
#include "topic_selection.hpp"

namespace delta::recording {

struct ReplayOptions {
  double rate = 1.0;                // 2 = twice as fast
  bool include_commands = false;    // commands and requests are replayed only when asked
  std::vector<std::string> topics;  // empty: every channel
  double start_delay_s = 0.5;       // after creating the writers: subscribers match before the first sample
};

class McapReplay {
 public:
  // Throws runtime::ConfigError naming the channel or the message when the recording cannot be
  // replayed (an unknown type, an encoding other than cdr/omgidl, a message that does not decode).
  McapReplay(const McapContents& contents, const ReplayOptions& options);
  ~McapReplay();

  // The channels that will be published, and the command channels left out.
  const std::vector<TopicSpec>& published() const { return published_; }
  const std::vector<TopicSpec>& skipped_commands() const { return skipped_; }
  size_t message_count() const;

  // Publishes everything on `p`; `stop` is polled between messages. Returns how many were written.
  size_t Run(runtime::Participant& p, const std::function<bool()>& stop);

 private:
  struct Decoded;
  double rate_, start_delay_s_;
  std::vector<TopicSpec> published_, skipped_;
  std::vector<Decoded> messages_;
};

}  // namespace delta::recording
