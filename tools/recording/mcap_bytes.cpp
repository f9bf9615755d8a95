#include "mcap_bytes.hpp"

#include "mcap_error.hpp"

namespace delta::recording {

void ByteReader::Need(uint64_t n, const char* field) const {
  if (n > b_.size() - pos_) {
    throw McapError(what_ + ": field '" + field + "' needs " + std::to_string(n) + " bytes at offset " +
                    std::to_string(pos_) + ", the record has " + std::to_string(b_.size() - pos_) + " left");
  }
}

}  // namespace delta::recording
