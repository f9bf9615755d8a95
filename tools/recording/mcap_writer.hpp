#pragma once
// Writes an MCAP file the way indexed readers (Foxglove, @mcap/core's McapIndexedReader) expect
// it: uncompressed chunks with a message index per channel after each, then a summary with the
// schemas, channels, chunk indexes and statistics, summary offsets and the footer. Schemas and
// channels are also written in the data section before the chunk that first uses them, and
// every chunk goes to disk when it closes, so that a killed recorder leaves a file readable
// up to its last complete chunk.
#include <cstdint>
#include <cstdio>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "mcap_bytes.hpp"

namespace delta::recording {

struct McapMessage {
  uint16_t channel_id = 0;
  uint32_t sequence = 0;
  uint64_t log_time_ns = 0;
  uint64_t publish_time_ns = 0;
  std::span<const uint8_t> data;
};

struct McapWriterOptions {
  size_t chunk_bytes = 256 * 1024;  // a chunk closes when its records reach this size
  std::string profile;              // "" : no ROS profile (omgidl schemas, cdr messages)
  std::string library = "delta-record";
};

class McapWriter {
 public:
  // Throws McapError naming the path and the system error when the file cannot be created.
  explicit McapWriter(const std::string& path, McapWriterOptions options = {});
  ~McapWriter();
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  uint16_t AddSchema(const std::string& name, const std::string& encoding, const std::string& data);
  uint16_t AddChannel(uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                      const std::map<std::string, std::string>& metadata = {});
  void Write(const McapMessage& m);
  // Closes the open chunk and writes it to disk (the recorder does so once a second).
  void FlushChunk();
  // Writes the summary and the footer; further writes are errors. Called by the destructor.
  void Close();

  uint64_t message_count() const { return message_count_; }
  uint32_t chunk_count() const { return static_cast<uint32_t>(chunk_indexes_.size()); }
  const std::string& path() const { return path_; }

 private:
  struct Schema {
    uint16_t id;
    std::string name, encoding, data;
  };
  struct Channel {
    uint16_t id, schema_id;
    std::string topic, encoding;
    std::map<std::string, std::string> metadata;
  };
  struct ChunkIndex {
    uint64_t start_ns, end_ns, offset, length;
    std::map<uint16_t, uint64_t> message_index_offsets;
    uint64_t message_index_length, size;
  };

  void Emit(const ByteWriter& w);
  void CheckOpen(const char* what) const;
  size_t WriteSummaryGroup(ByteWriter& w, Op op, std::vector<std::pair<Op, std::pair<uint64_t, uint64_t>>>& groups,
                           uint64_t summary_start);

  std::string path_;
  McapWriterOptions options_;
  std::FILE* file_ = nullptr;
  uint64_t offset_ = 0;
  uint32_t data_crc_ = 0;
  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  std::vector<ChunkIndex> chunk_indexes_;
  // The open chunk: its records and each channel's (log time, offset in the records) pairs.
  ByteWriter chunk_;
  std::map<uint16_t, std::vector<std::pair<uint64_t, uint64_t>>> chunk_index_;
  uint64_t chunk_start_ns_ = 0, chunk_end_ns_ = 0;
  uint64_t message_count_ = 0, start_ns_ = 0, end_ns_ = 0;
  std::map<uint16_t, uint64_t> channel_counts_;
};

}  // namespace delta::recording
