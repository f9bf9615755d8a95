#pragma once
// The DELTA IDL as one self-contained text (every file, in dependency order, without #include
// lines): the `omgidl` schema MCAP recordings carry, so that readers decode the CDR by name.
#include <string_view>

namespace delta::msg {

std::string_view IdlText();

}  // namespace delta::msg
