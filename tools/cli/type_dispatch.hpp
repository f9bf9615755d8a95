#pragma once
// Calls f.template operator()<T>() for the DELTA message type whose IDL name is `type`;
// returns false when no DELTA type has that name.
#include <string_view>

#include "delta/msg/messages.hpp"

namespace delta::tools {

template <class F>
bool WithType(std::string_view type, F&& f) {
  bool found = false;
  msg::ForEachType([&]<class T>() {
    if (!found && msg::MsgTraits<T>::kName == type) {
      found = true;
      f.template operator()<T>();
    }
  });
  return found;
}

}  // namespace delta::tools
