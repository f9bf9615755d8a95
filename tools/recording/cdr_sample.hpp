#pragma once
// Recorded CDR (the 4-byte encapsulation header and the body, as dds_takecdr delivers it) back
// into an idlc-generated sample, through Cyclone's own stream code: the body is validated first
// (dds_stream_normalize_data checks every length, bound and enum), so that a corrupt recording is
// refused with the reason instead of becoming a sample.
#include <cstdint>
#include <span>
#include <string>

#include <dds/dds.h>

namespace delta::recording {

// Fills `sample` (of descriptor `d`'s type, zero-initialised by the caller); returns false with
// `why` set when the bytes are not a valid sample of that type.
bool DecodeCdr(const dds_topic_descriptor_t& d, std::span<const uint8_t> cdr, void* sample, std::string* why);

}  // namespace delta::recording
