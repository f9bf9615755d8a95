#include "cdr_sample.hpp"

#include <bit>
#include <cstdio>
#include <vector>

#include <dds/ddsi/ddsi_cdrstream.h>

namespace delta::recording {

namespace {

// Encapsulation identifiers (the first two bytes, big-endian on the wire).
constexpr uint16_t kCdrBe = 0x0000, kCdrLe = 0x0001, kCdr2Be = 0x0006, kCdr2Le = 0x0007;
constexpr uint32_t kXcdr1 = 1, kXcdr2 = 2;
constexpr size_t kEncapsulation = 4;

}  // namespace

bool DecodeCdr(const dds_topic_descriptor_t& d, std::span<const uint8_t> cdr, void* sample, std::string* why) {
  if (cdr.size() < kEncapsulation) {
    *why = "shorter (" + std::to_string(cdr.size()) + " bytes) than the CDR encapsulation header";
    return false;
  }
  const uint16_t id = static_cast<uint16_t>(cdr[0] << 8 | cdr[1]);
  bool big_endian;
  uint32_t xcdr;
  switch (id) {
    case kCdrBe:
    case kCdrLe:
      big_endian = id == kCdrBe;
      xcdr = kXcdr1;
      break;
    case kCdr2Be:
    case kCdr2Le:
      big_endian = id == kCdr2Be;
      xcdr = kXcdr2;
      break;
    default:
      char hex[8];
      std::snprintf(hex, sizeof hex, "%04x", id);
      *why = std::string("encapsulation 0x") + hex + " is not plain CDR or XCDR2 (the DELTA types are @final)";
      return false;
  }
  const bool bswap = big_endian != (std::endian::native == std::endian::big);
  std::vector<char> body(cdr.begin() + kEncapsulation, cdr.end());
  uint32_t off = 0;
  if (!dds_stream_normalize_data(body.data(), &off, static_cast<uint32_t>(body.size()), bswap, xcdr, d.m_ops)) {
    *why = "the " + std::to_string(body.size()) + "-byte body is not a valid " + d.m_typename +
           " (a length, bound or enum value is out of range)";
    return false;
  }
  dds_istream_t is;
  dds_istream_init(&is, static_cast<uint32_t>(body.size()), body.data(), xcdr);
  dds_stream_read(&is, static_cast<char*>(sample), d.m_ops);
  dds_istream_fini(&is);
  return true;
}

}  // namespace delta::recording
