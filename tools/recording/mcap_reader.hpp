#pragma once
// Reads an MCAP file as this project writes it (uncompressed chunks, schemas and channels in
// the data section or in chunks): every message in file order, the statistics of the summary, and
// — for a file whose writer was killed — everything up to the last complete record, with the
// reason reading stopped. A file that is not MCAP, a chunk whose CRC does not match or a record
// that does not parse is an McapError naming the file and the byte. ScanMcap hands each message
// over where it lies in the mapped file (memory independent of the file's length); ReadMcap
// copies them all (tests, small files).
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "mcap_file.hpp"

namespace delta::recording {

struct McapSchemaInfo {
  uint16_t id = 0;
  std::string name, encoding, data;
};

struct McapChannelInfo {
  uint16_t id = 0, schema_id = 0;
  std::string topic, message_encoding;
  std::map<std::string, std::string> metadata;
};

struct McapRecordedMessage {
  uint16_t channel_id = 0;
  uint32_t sequence = 0;
  uint64_t log_time_ns = 0, publish_time_ns = 0;
  std::vector<uint8_t> data;
};

struct McapStatistics {
  uint64_t message_count = 0;
  uint16_t schema_count = 0;
  uint32_t channel_count = 0, chunk_count = 0;
  uint64_t message_start_ns = 0, message_end_ns = 0;
  std::map<uint16_t, uint64_t> channel_message_counts;
};

struct McapContents {
  std::string profile, library;
  std::map<uint16_t, McapSchemaInfo> schemas;
  std::map<uint16_t, McapChannelInfo> channels;
  std::vector<McapRecordedMessage> messages;
  uint32_t chunks = 0;  // complete chunks read
  uint64_t file_bytes = 0;
  std::optional<McapStatistics> statistics;  // from the summary (absent in a truncated file)
  bool complete = false;                     // data end, summary, footer and closing magic present
  std::string truncation;                    // why reading stopped early; empty when complete
};

// One message as it lies in the file: `data` points into the McapFile it was scanned from.
struct McapMessageView {
  uint16_t channel_id = 0;
  uint32_t sequence = 0;
  uint64_t log_time_ns = 0, publish_time_ns = 0;
  std::span<const uint8_t> data;
};
using McapMessageSink = std::function<void(const McapMessageView&)>;

// Walks `file` record by record: the header, schemas, channels, statistics and the file's state
// go into the result (its `messages` left empty), each message to `sink` as it is reached (every
// channel defined before it).
McapContents ScanMcap(const McapFile& file, const McapMessageSink& sink);

// Everything, each message copied into `messages`.
McapContents ReadMcap(const std::string& path);

}  // namespace delta::recording
