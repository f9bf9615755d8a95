#include "mcap_writer.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>

#include <zlib.h>

#include "mcap_error.hpp"

namespace delta::recording {

namespace {

uint32_t Crc(uint32_t crc, std::span<const uint8_t> b) {
  return static_cast<uint32_t>(crc32(crc, b.data(), static_cast<uInt>(b.size())));
}

void PutSchema(ByteWriter& w, uint16_t id, const std::string& name, const std::string& encoding,
               const std::string& data) {
  const size_t at = w.BeginRecord(Op::kSchema);
  w.Put<uint16_t>(id);
  w.PutString(name);
  w.PutString(encoding);
  w.PutString(data);  // bytes with a uint32 length: the same layout as a string
  w.FinishRecord(at);
}

// A map<uint16, uint64> as MCAP lays it out: its byte length, then (key, value) pairs (the chunk
// index's message index offsets, the statistics' per-channel counts).
void PutChannelMap(ByteWriter& w, const std::map<uint16_t, uint64_t>& m) {
  w.Put<uint32_t>(static_cast<uint32_t>(m.size() * (sizeof(uint16_t) + sizeof(uint64_t))));
  for (const auto& [channel, value] : m) {
    w.Put<uint16_t>(channel);
    w.Put<uint64_t>(value);
  }
}

void PutChannel(ByteWriter& w, uint16_t id, uint16_t schema_id, const std::string& topic, const std::string& encoding,
                const std::map<std::string, std::string>& metadata) {
  const size_t at = w.BeginRecord(Op::kChannel);
  w.Put<uint16_t>(id);
  w.Put<uint16_t>(schema_id);
  w.PutString(topic);
  w.PutString(encoding);
  ByteWriter map;
  for (const auto& [k, v] : metadata) {
    map.PutString(k);
    map.PutString(v);
  }
  w.Put<uint32_t>(static_cast<uint32_t>(map.size()));
  w.PutRaw(map.bytes());
  w.FinishRecord(at);
}

}  // namespace

McapWriter::McapWriter(const std::string& path, McapWriterOptions options) : path_(path), options_(std::move(options)) {
  file_ = std::fopen(path.c_str(), "wb");
  if (!file_) throw McapError("cannot write '" + path + "': " + std::strerror(errno));
  ByteWriter w;
  w.PutRaw(kMcapMagic);
  const size_t at = w.BeginRecord(Op::kHeader);
  w.PutString(options_.profile);
  w.PutString(options_.library);
  w.FinishRecord(at);
  Emit(w);
}

McapWriter::~McapWriter() {
  try {
    Close();
  } catch (...) {
    // A destructor must not throw; Close() called explicitly reports the error.
  }
}

void McapWriter::CheckOpen(const char* what) const {
  if (!file_) throw McapError(std::string(what) + " on '" + path_ + "' after it was closed");
}

void McapWriter::Emit(const ByteWriter& w) {
  if (std::fwrite(w.bytes().data(), 1, w.size(), file_) != w.size()) {
    throw McapError("writing '" + path_ + "' failed at byte " + std::to_string(offset_) + ": " + std::strerror(errno));
  }
  data_crc_ = Crc(data_crc_, w.bytes());
  offset_ += w.size();
}

uint16_t McapWriter::AddSchema(const std::string& name, const std::string& encoding, const std::string& data) {
  CheckOpen("adding a schema");
  const auto id = static_cast<uint16_t>(schemas_.size() + 1);  // 0 means "no schema"
  schemas_.push_back({id, name, encoding, data});
  ByteWriter w;
  PutSchema(w, id, name, encoding, data);
  Emit(w);
  return id;
}

uint16_t McapWriter::AddChannel(uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                                const std::map<std::string, std::string>& metadata) {
  CheckOpen("adding a channel");
  if (schema_id == 0 || schema_id > schemas_.size()) {
    throw McapError("channel '" + topic + "' names schema " + std::to_string(schema_id) + ", which was not added");
  }
  const auto id = static_cast<uint16_t>(channels_.size());
  channels_.push_back({id, schema_id, topic, message_encoding, metadata});
  ByteWriter w;
  PutChannel(w, id, schema_id, topic, message_encoding, metadata);
  Emit(w);
  return id;
}

void McapWriter::Write(const McapMessage& m) {
  CheckOpen("writing a message");
  if (m.channel_id >= channels_.size()) {
    throw McapError("message on channel " + std::to_string(m.channel_id) + ", which was not added to '" + path_ + "'");
  }
  if (chunk_.size() == 0) chunk_start_ns_ = chunk_end_ns_ = m.log_time_ns;
  chunk_start_ns_ = std::min(chunk_start_ns_, m.log_time_ns);
  chunk_end_ns_ = std::max(chunk_end_ns_, m.log_time_ns);
  chunk_index_[m.channel_id].emplace_back(m.log_time_ns, chunk_.size());
  const size_t at = chunk_.BeginRecord(Op::kMessage);
  chunk_.Put<uint16_t>(m.channel_id);
  chunk_.Put<uint32_t>(m.sequence);
  chunk_.Put<uint64_t>(m.log_time_ns);
  chunk_.Put<uint64_t>(m.publish_time_ns);
  chunk_.PutRaw(m.data);
  chunk_.FinishRecord(at);
  if (message_count_ == 0) start_ns_ = end_ns_ = m.log_time_ns;
  start_ns_ = std::min(start_ns_, m.log_time_ns);
  end_ns_ = std::max(end_ns_, m.log_time_ns);
  ++message_count_;
  ++channel_counts_[m.channel_id];
  if (chunk_.size() >= options_.chunk_bytes) FlushChunk();
}

void McapWriter::FlushChunk() {
  CheckOpen("flushing a chunk");
  if (chunk_.size() == 0) return;
  ChunkIndex index{chunk_start_ns_, chunk_end_ns_, offset_, 0, {}, 0, chunk_.size()};
  ByteWriter w;
  const size_t at = w.BeginRecord(Op::kChunk);
  w.Put<uint64_t>(chunk_start_ns_);
  w.Put<uint64_t>(chunk_end_ns_);
  w.Put<uint64_t>(chunk_.size());
  w.Put<uint32_t>(Crc(0, chunk_.bytes()));
  w.PutString("");  // no compression: readers need no decompression handlers
  w.Put<uint64_t>(chunk_.size());
  w.PutRaw(chunk_.bytes());
  w.FinishRecord(at);
  index.length = w.size();
  for (const auto& [channel, entries] : chunk_index_) {
    index.message_index_offsets[channel] = offset_ + w.size();
    const size_t mat = w.BeginRecord(Op::kMessageIndex);
    w.Put<uint16_t>(channel);
    w.Put<uint32_t>(static_cast<uint32_t>(entries.size() * 16));
    for (const auto& [t, off] : entries) {
      w.Put<uint64_t>(t);
      w.Put<uint64_t>(off);
    }
    w.FinishRecord(mat);
  }
  index.message_index_length = w.size() - index.length;
  Emit(w);
  if (std::fflush(file_) != 0) throw McapError("flushing '" + path_ + "': " + std::strerror(errno));
  chunk_indexes_.push_back(std::move(index));
  chunk_.clear();
  chunk_index_.clear();
}

void McapWriter::Close() {
  if (!file_) return;
  FlushChunk();
  ByteWriter w;
  size_t at = w.BeginRecord(Op::kDataEnd);
  w.Put<uint32_t>(data_crc_);
  w.FinishRecord(at);
  const uint64_t summary_start = offset_ + w.size();
  const size_t summary_begin = w.size();
  std::vector<std::pair<Op, std::pair<uint64_t, uint64_t>>> groups;  // opcode, (start, length)
  auto group = [&](Op op, auto&& body) {
    const size_t begin = w.size();
    body();
    groups.push_back({op, {offset_ + begin, w.size() - begin}});
  };
  group(Op::kSchema, [&] {
    for (const auto& s : schemas_) PutSchema(w, s.id, s.name, s.encoding, s.data);
  });
  group(Op::kChannel, [&] {
    for (const auto& c : channels_) PutChannel(w, c.id, c.schema_id, c.topic, c.encoding, c.metadata);
  });
  group(Op::kChunkIndex, [&] {
    for (const auto& c : chunk_indexes_) {
      const size_t cat = w.BeginRecord(Op::kChunkIndex);
      w.Put<uint64_t>(c.start_ns);
      w.Put<uint64_t>(c.end_ns);
      w.Put<uint64_t>(c.offset);
      w.Put<uint64_t>(c.length);
      PutChannelMap(w, c.message_index_offsets);
      w.Put<uint64_t>(c.message_index_length);
      w.PutString("");
      w.Put<uint64_t>(c.size);  // compressed size: the same, uncompressed
      w.Put<uint64_t>(c.size);
      w.FinishRecord(cat);
    }
  });
  group(Op::kStatistics, [&] {
    const size_t sat = w.BeginRecord(Op::kStatistics);
    w.Put<uint64_t>(message_count_);
    w.Put<uint16_t>(static_cast<uint16_t>(schemas_.size()));
    w.Put<uint32_t>(static_cast<uint32_t>(channels_.size()));
    w.Put<uint32_t>(0);  // attachments
    w.Put<uint32_t>(0);  // metadata
    w.Put<uint32_t>(static_cast<uint32_t>(chunk_indexes_.size()));
    w.Put<uint64_t>(start_ns_);
    w.Put<uint64_t>(end_ns_);
    PutChannelMap(w, channel_counts_);
    w.FinishRecord(sat);
  });
  const uint64_t summary_offset_start = offset_ + w.size();
  for (const auto& [op, range] : groups) {
    at = w.BeginRecord(Op::kSummaryOffset);
    w.Put<uint8_t>(static_cast<uint8_t>(op));
    w.Put<uint64_t>(range.first);
    w.Put<uint64_t>(range.second);
    w.FinishRecord(at);
  }
  at = w.BeginRecord(Op::kFooter);
  w.Put<uint64_t>(summary_start);
  w.Put<uint64_t>(summary_offset_start);
  w.Patch<uint64_t>(at, 8 + 8 + 4);  // the length is part of what the CRC covers
  // The summary CRC covers the summary up to and including the footer's offsets.
  const std::span<const uint8_t> covered(w.bytes().data() + summary_begin, w.size() - summary_begin);
  w.Put<uint32_t>(Crc(0, covered));
  w.FinishRecord(at);
  w.PutRaw(kMcapMagic);
  Emit(w);
  std::FILE* f = file_;
  file_ = nullptr;
  if (std::fclose(f) != 0) throw McapError("closing '" + path_ + "': " + std::strerror(errno));
}

}  // namespace delta::recording
