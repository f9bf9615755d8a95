#pragma once
// Error types of the runtime. Bad input (configuration, parameters, DDS failures) becomes a
// typed exception whose message says what failed and where; bugs abort via DELTA_DEMAND
// (delta/core/error.hpp).
#include <stdexcept>
#include <string>

#include <dds/dds.h>

#include "delta/core/error.hpp"

namespace delta::runtime {

// A Cyclone DDS call failed; the message carries dds_strretcode's text.
class DdsError : public std::runtime_error {
 public:
  DdsError(const std::string& what, dds_return_t code)
      : std::runtime_error(what + ": " + dds_strretcode(code)), code_(code) {}
  dds_return_t code() const { return code_; }

 private:
  dds_return_t code_;
};

// Invalid configuration: the one class of every layer (delta/core/error.hpp).
using ConfigError = core::ConfigError;

// Throws DdsError when a DDS call returned a negative code; returns the value otherwise.
// DDS Security's refusal is said in words: the API gives only -13 and the reason is in Cyclone's
// finest trace.
inline dds_return_t CheckDds(dds_return_t rc, const std::string& what) {
  if (rc == DDS_RETCODE_NOT_ALLOWED_BY_SECURITY) {
    throw DdsError(what +
                       ": refused by DDS Security — the permissions of this participant's identity do not grant "
                       "it (delta security init writes them; see permissions.xml)",
                   rc);
  }
  if (rc < 0) throw DdsError(what, rc);
  return rc;
}

}  // namespace delta::runtime
