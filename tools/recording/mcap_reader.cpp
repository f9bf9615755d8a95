#include "mcap_reader.hpp"

#include <algorithm>
#include <iterator>

#include <zlib.h>

#include "mcap_bytes.hpp"
#include "mcap_error.hpp"

namespace delta::recording {

namespace {

std::string OpName(uint8_t op) {
  static const char* kNames[] = {"?",          "Header",        "Footer",          "Schema",
                                 "Channel",    "Message",       "Chunk",           "MessageIndex",
                                 "ChunkIndex", "Attachment",    "AttachmentIndex", "Statistics",
                                 "Metadata",   "MetadataIndex", "SummaryOffset",   "DataEnd"};
  return op < std::size(kNames) ? kNames[op] : "opcode " + std::to_string(op);
}

class Parser {
 public:
  Parser(McapContents& out, const McapMessageSink& sink) : out_(out), sink_(sink) {}

  void Schema(ByteReader& r) {
    McapSchemaInfo s;
    s.id = r.Get<uint16_t>("id");
    s.name = r.GetString("name");
    s.encoding = r.GetString("encoding");
    s.data = r.GetString("data");
    out_.schemas.try_emplace(s.id, std::move(s));
  }
  void Channel(ByteReader& r, const std::string& where) {
    McapChannelInfo c;
    c.id = r.Get<uint16_t>("id");
    c.schema_id = r.Get<uint16_t>("schema_id");
    c.topic = r.GetString("topic");
    c.message_encoding = r.GetString("message_encoding");
    ByteReader map(r.GetRaw(r.Get<uint32_t>("metadata length"), "metadata"), where + " metadata");
    while (map.remaining() > 0) {
      std::string k = map.GetString("key");
      c.metadata[k] = map.GetString("value");
    }
    if (c.schema_id != 0 && !out_.schemas.count(c.schema_id)) {
      throw McapError(where + ": channel '" + c.topic + "' names schema " + std::to_string(c.schema_id) +
                      ", which no earlier record defines");
    }
    out_.channels.try_emplace(c.id, std::move(c));
  }
  void Message(ByteReader& r, const std::string& where) {
    McapMessageView m;
    m.channel_id = r.Get<uint16_t>("channel_id");
    m.sequence = r.Get<uint32_t>("sequence");
    m.log_time_ns = r.Get<uint64_t>("log_time");
    m.publish_time_ns = r.Get<uint64_t>("publish_time");
    m.data = r.Rest();
    if (!out_.channels.count(m.channel_id)) {
      throw McapError(where + ": message on channel " + std::to_string(m.channel_id) +
                      ", which no earlier record defines");
    }
    sink_(m);
  }
  void Chunk(ByteReader& r, const std::string& where) {
    r.Get<uint64_t>("message_start_time");
    r.Get<uint64_t>("message_end_time");
    const auto uncompressed_size = r.Get<uint64_t>("uncompressed_size");
    const auto crc = r.Get<uint32_t>("uncompressed_crc");
    const std::string compression = r.GetString("compression");
    if (!compression.empty()) {
      throw McapError(where + ": the chunk is compressed with '" + compression +
                      "'; delta reads uncompressed chunks only (write the file with delta record)");
    }
    auto records = r.GetRaw(r.Get<uint64_t>("records length"), "records");
    if (records.size() != uncompressed_size) {
      throw McapError(where + ": records are " + std::to_string(records.size()) + " bytes, the chunk says " +
                      std::to_string(uncompressed_size));
    }
    if (crc != 0 && crc32(0, records.data(), static_cast<uInt>(records.size())) != crc) {
      throw McapError(where + ": the chunk's CRC does not match its records (the file is corrupt)");
    }
    size_t pos = 0;
    while (pos < records.size()) {
      const std::string inner = where + ", record at chunk offset " + std::to_string(pos);
      ByteReader head(records.subspan(pos), inner);
      const auto op = head.Get<uint8_t>("opcode");
      ByteReader body(head.GetRaw(head.Get<uint64_t>("length"), "content"), inner + " (" + OpName(op) + ")");
      Dispatch(op, body, inner);
      pos += head.pos();
    }
    ++out_.chunks;
  }
  void Statistics(ByteReader& r) {
    McapStatistics s;
    s.message_count = r.Get<uint64_t>("message_count");
    s.schema_count = r.Get<uint16_t>("schema_count");
    s.channel_count = r.Get<uint32_t>("channel_count");
    r.Get<uint32_t>("attachment_count");
    r.Get<uint32_t>("metadata_count");
    s.chunk_count = r.Get<uint32_t>("chunk_count");
    s.message_start_ns = r.Get<uint64_t>("message_start_time");
    s.message_end_ns = r.Get<uint64_t>("message_end_time");
    ByteReader map(r.GetRaw(r.Get<uint32_t>("channel_message_counts length"), "channel_message_counts"), "statistics");
    while (map.remaining() > 0) {
      const auto ch = map.Get<uint16_t>("channel");
      s.channel_message_counts[ch] = map.Get<uint64_t>("count");
    }
    out_.statistics = s;
  }
  // Records not listed (indexes, attachments, metadata, unknown opcodes) are skipped, as the
  // specification asks of readers.
  void Dispatch(uint8_t op, ByteReader& body, const std::string& where) {
    switch (static_cast<Op>(op)) {
      case Op::kSchema:
        return Schema(body);
      case Op::kChannel:
        return Channel(body, where);
      case Op::kMessage:
        return Message(body, where);
      case Op::kChunk:
        return Chunk(body, where);
      case Op::kStatistics:
        return Statistics(body);
      default:
        return;
    }
  }

 private:
  McapContents& out_;
  const McapMessageSink& sink_;
};

}  // namespace

McapContents ScanMcap(const McapFile& mapped, const McapMessageSink& sink) {
  const std::span<const uint8_t> file = mapped.bytes();
  const std::string& path = mapped.path();
  McapContents out;
  out.file_bytes = file.size();
  if (file.size() < kMcapMagic.size() || !std::equal(kMcapMagic.begin(), kMcapMagic.end(), file.begin())) {
    throw McapError("'" + path + "' is not an MCAP file (it does not start with the MCAP magic)");
  }
  Parser parser(out, sink);
  size_t pos = kMcapMagic.size();
  bool first = true, in_summary = false;
  for (;;) {
    if (file.size() - pos < kRecordPrefix) {
      out.truncation = "the file ends at byte " + std::to_string(file.size()) +
                       (in_summary ? " inside the summary" : " before the data end record") +
                       " (the recorder was stopped before it closed the file)";
      break;
    }
    const uint8_t op = file[pos];
    ByteReader head(file.subspan(pos + 1, 8), "record at byte " + std::to_string(pos));
    const auto length = head.Get<uint64_t>("length");
    const std::string where = "'" + path + "': " + OpName(op) + " record at byte " + std::to_string(pos);
    if (length > file.size() - pos - kRecordPrefix) {
      out.truncation = OpName(op) + " record at byte " + std::to_string(pos) + " is cut off (" +
                       std::to_string(length) + " bytes, " + std::to_string(file.size() - pos - kRecordPrefix) +
                       " left): read up to the last complete record";
      break;
    }
    ByteReader body(file.subspan(pos + kRecordPrefix, length), where);
    pos += kRecordPrefix + length;
    if (first && static_cast<Op>(op) != Op::kHeader) throw McapError(where + ": the first record is not a Header");
    if (first) {
      out.profile = body.GetString("profile");
      out.library = body.GetString("library");
      first = false;
      continue;
    }
    if (static_cast<Op>(op) == Op::kDataEnd) in_summary = true;
    if (static_cast<Op>(op) == Op::kFooter) {
      const bool magic = file.size() - pos == kMcapMagic.size() &&
                         std::equal(kMcapMagic.begin(), kMcapMagic.end(), file.begin() + static_cast<long>(pos));
      if (!magic) throw McapError(where + ": the footer is not followed by the closing MCAP magic");
      out.complete = true;
      break;
    }
    // The summary repeats schemas and channels; its messages-free records are read the same way.
    parser.Dispatch(op, body, where);
  }
  return out;
}

McapContents ReadMcap(const std::string& path) {
  const McapFile file(path);
  std::vector<McapRecordedMessage> messages;
  McapContents out = ScanMcap(file, [&](const McapMessageView& v) {
    messages.push_back({v.channel_id, v.sequence, v.log_time_ns, v.publish_time_ns, {v.data.begin(), v.data.end()}});
  });
  out.messages = std::move(messages);
  return out;
}

}  // namespace delta::recording
