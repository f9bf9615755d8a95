#pragma once
// The MCAP container (https://mcap.dev/spec, version 0): the magic and the record opcodes this
// project writes and reads. Every record is opcode (uint8), content length (uint64 LE), content.
#include <array>
#include <cstdint>

namespace delta::recording {

inline constexpr std::array<uint8_t, 8> kMcapMagic = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

enum class Op : uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

// Bytes of a record's opcode and length prefix.
inline constexpr uint64_t kRecordPrefix = 1 + 8;

}  // namespace delta::recording
