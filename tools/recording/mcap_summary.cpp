#include "mcap_summary.hpp"

#include <algorithm>
#include <cstdio>
#include <map>

namespace delta::recording {

namespace {

std::string Format(const char* fmt, auto... args) {
  char buf[512];
  std::snprintf(buf, sizeof buf, fmt, args...);
  return buf;
}

}  // namespace

std::string DescribeMcap(const std::string& path) {
  std::map<uint16_t, std::pair<uint64_t, uint64_t>> span;  // channel -> first, last log time
  std::map<uint16_t, uint64_t> count, max_gap, last;       // per channel; gaps show lost links
  uint64_t t_min = UINT64_MAX, t_max = 0;
  size_t messages = 0;
  const McapFile file(path);
  const McapContents c = ScanMcap(file, [&](const McapMessageView& m) {
    auto [it, added] = span.try_emplace(m.channel_id, m.log_time_ns, m.log_time_ns);
    it->second.first = std::min(it->second.first, m.log_time_ns);
    it->second.second = std::max(it->second.second, m.log_time_ns);
    ++count[m.channel_id];
    if (const auto l = last.find(m.channel_id); l != last.end() && m.log_time_ns > l->second)
      max_gap[m.channel_id] = std::max(max_gap[m.channel_id], m.log_time_ns - l->second);
    last[m.channel_id] = m.log_time_ns;
    t_min = std::min(t_min, m.log_time_ns);
    t_max = std::max(t_max, m.log_time_ns);
    ++messages;
  });
  const double duration = messages == 0 ? 0.0 : static_cast<double>(t_max - t_min) * 1e-9;
  std::string out = Format("file:      %s (%.1f KiB)\n", path.c_str(), static_cast<double>(c.file_bytes) / 1024.0);
  out += Format("library:   %s   profile: '%s'\n", c.library.c_str(), c.profile.c_str());
  out += Format("duration:  %.3f s\n", duration);
  out += Format("messages:  %zu in %u chunk(s), %zu channel(s), %zu schema(s)\n", messages, c.chunks, c.channels.size(),
                c.schemas.size());
  if (c.complete) {
    out += "state:     complete (summary, chunk indexes and statistics present)\n";
    if (c.statistics && c.statistics->message_count != messages) {
      out += Format("WARNING:   the statistics count %llu messages, the chunks hold %zu\n",
                    static_cast<unsigned long long>(c.statistics->message_count), messages);
    }
  } else {
    out += "state:     TRUNCATED: " + c.truncation + "\n";
  }
  out += Format("%-72s%8s%18s%13s\n", "channels:", "messages", "rate", "largest gap");
  for (const auto& [id, ch] : c.channels) {
    const auto s = c.schemas.find(ch.schema_id);
    const uint64_t n = count.count(id) ? count[id] : 0;
    const double dt = n > 1 ? static_cast<double>(span[id].second - span[id].first) * 1e-9 : 0.0;
    out += Format("  %-32s %-36s %8llu msgs %9.1f Hz %8.3f s  [%s/%s]\n", ch.topic.c_str(),
                  s == c.schemas.end() ? "(no schema)" : s->second.name.c_str(), static_cast<unsigned long long>(n),
                  dt > 0 ? static_cast<double>(n - 1) / dt : 0.0, static_cast<double>(max_gap[id]) * 1e-9,
                  ch.message_encoding.c_str(), s == c.schemas.end() ? "-" : s->second.encoding.c_str());
  }
  return out;
}

}  // namespace delta::recording
