#pragma once
// Error types of the runtime. Bad input (configuration, parameters, DDS failures) becomes a
// typed exception whose message says what failed and where; bugs abort via DELTA_DEMAND.
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include <dds/dds.h>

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

// Invalid configuration: YAML files, parameters, bringup files, command lines.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws DdsError when a DDS call returned a negative code; returns the value otherwise.
inline dds_return_t CheckDds(dds_return_t rc, const std::string& what) {
  if (rc < 0) throw DdsError(what, rc);
  return rc;
}

}  // namespace delta::runtime

// Developer invariant, always on: a violation is a bug, never bad input.
#define DELTA_DEMAND(cond)                                                              \
  do {                                                                                  \
    if (!(cond)) {                                                                      \
      std::fprintf(stderr, "%s:%d: DELTA_DEMAND(%s) failed\n", __FILE__, __LINE__, #cond); \
      std::abort();                                                                     \
    }                                                                                   \
  } while (0)
