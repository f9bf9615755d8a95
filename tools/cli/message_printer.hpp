#pragma once
// YAML-like printing of any DELTA message through the generated reflection.
#include <string>

namespace delta::tools {

template <class T>
std::string ToYaml(const T& msg);

}  // namespace delta::tools

#include "message_printer_impl.hpp"
