#pragma once
// The errors every layer shares. Bad input (configuration, parameters, command lines) becomes a
// ConfigError whose message says what failed and where; bugs abort via DELTA_DEMAND.
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

namespace delta::core {

// Invalid configuration: YAML files, parameters, bringup files, command lines.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace delta::core

// Developer invariant, always on: a violation is a bug, never bad input.
#define DELTA_DEMAND(cond)                                                                 \
  do {                                                                                     \
    if (!(cond)) {                                                                         \
      std::fprintf(stderr, "%s:%d: DELTA_DEMAND(%s) failed\n", __FILE__, __LINE__, #cond); \
      std::abort();                                                                        \
    }                                                                                      \
  } while (0)
