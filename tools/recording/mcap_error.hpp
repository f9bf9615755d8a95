#pragma once
#include <stdexcept>
#include <string>

namespace delta::recording {

// A file that is not MCAP, a record that does not parse, or a file that cannot be written; the
// message names the file and the byte offset or the system error.
class McapError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace delta::recording
