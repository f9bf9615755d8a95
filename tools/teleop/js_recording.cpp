#include "js_recording.hpp"

#include <fstream>
#include <map>
#include <sstream>

#include <linux/joystick.h>

#include "delta/core/error.hpp"

namespace delta::teleop {

namespace {

const std::map<std::string, uint8_t> kTypes = {{"axis", JS_EVENT_AXIS},
                                               {"button", JS_EVENT_BUTTON},
                                               {"init-axis", JS_EVENT_AXIS | JS_EVENT_INIT},
                                               {"init-button", JS_EVENT_BUTTON | JS_EVENT_INIT}};

std::vector<uint8_t> RawBytes(std::istringstream& in, const std::string& where) {
  std::vector<uint8_t> bytes;
  std::string word;
  while (in >> word) {
    size_t used = 0;
    unsigned long b = 0;
    try {
      b = std::stoul(word, &used, 16);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != word.size() || b > 0xff) throw core::ConfigError(where + ": '" + word + "' is no hex byte");
    bytes.push_back(static_cast<uint8_t>(b));
  }
  return bytes;
}

}  // namespace

std::vector<JsRecord> LoadJsRecording(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw core::ConfigError("cannot read the joystick recording " + path);
  std::vector<JsRecord> out;
  std::string line;
  uint32_t last_ms = 0;
  for (int n = 1; std::getline(f, line); ++n) {
    const std::string where = path + ":" + std::to_string(n);
    std::istringstream in(line);
    std::string first;
    if (!(in >> first) || first[0] == '#') continue;
    if (first == "raw") {
      out.push_back({last_ms, RawBytes(in, where)});
      continue;
    }
    std::string type, extra;
    long time = -1, number = -1, value = 0;
    std::istringstream t(first);
    if (!(t >> time) || !t.eof() || !(in >> type >> number >> value) || (in >> extra))
      throw core::ConfigError(where + ": expected 'TIME_MS TYPE NUMBER VALUE' or 'raw HEX...', got '" + line + "'");
    const auto kind = kTypes.find(type);
    if (kind == kTypes.end())
      throw core::ConfigError(where + ": unknown type '" + type + "' (axis, button, init-axis, init-button)");
    if (time < last_ms || time > 0xffffffffL) throw core::ConfigError(where + ": time goes backwards or overflows");
    if (number < 0 || number > 255 || value < -32768 || value > 32767)
      throw core::ConfigError(where + ": number 0..255 and value -32768..32767 expected");
    js_event e{};
    e.time = last_ms = static_cast<uint32_t>(time);
    e.type = kind->second;
    e.number = static_cast<uint8_t>(number);
    e.value = static_cast<int16_t>(value);
    const auto* b = reinterpret_cast<const uint8_t*>(&e);
    out.push_back({last_ms, std::vector<uint8_t>(b, b + sizeof e)});
  }
  return out;
}

}  // namespace delta::teleop
