#pragma once
// Republishes a recording: every message decoded and checked before the first is published (a
// corrupt file publishes nothing), command topics left out unless asked for, the recorded spacing
// kept (scaled by the rate). From a file, the messages stay in the mapped file: the replay keeps
// about 40 bytes a message (its place and time), and decodes each again as it publishes it.
#include <cstdint>
#include <functional>
#include <map>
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
  // The file mapped, not read (McapError when it is not a readable MCAP file).
  McapReplay(const std::string& path, const ReplayOptions& options);
  // Messages already in memory: `contents` must outlive the replay.
  McapReplay(const McapContents& contents, const ReplayOptions& options);
  ~McapReplay();

  // A file whose recorder was stopped before closing it: what was read, and why it ended.
  bool complete() const { return complete_; }
  const std::string& truncation() const { return truncation_; }

  // The channels that will be published, and the command channels left out.
  const std::vector<TopicSpec>& published() const { return published_; }
  const std::vector<TopicSpec>& skipped_commands() const { return skipped_; }
  size_t message_count() const;

  // Publishes everything on `p`; `stop` is polled between messages. Returns how many were written.
  size_t Run(runtime::Participant& p, const std::function<bool()>& stop);

 private:
  struct Entry;
  using MessageWalk = std::function<void(const McapMessageSink&)>;
  // The channels to publish, from the schemas and channels of `c`.
  void Select(const McapContents& c, const ReplayOptions& options);
  // Every selected message checked and indexed, sorted by log time.
  void Index(const MessageWalk& walk);

  double rate_, start_delay_s_;
  bool complete_ = true;
  std::string truncation_;
  std::unique_ptr<McapFile> file_;  // from a path: the mapping the entries point into
  std::vector<TopicSpec> published_, skipped_;
  std::map<uint16_t, size_t> topic_of_;  // channel -> index in published_
  std::vector<Entry> messages_;
};

}  // namespace delta::recording
