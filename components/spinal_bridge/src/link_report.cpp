#include "delta/spinal_bridge/link_report.hpp"

#include <chrono>
#include <cstdio>

namespace delta::spinal_bridge {

void LinkRate::Update(runtime::Time now, const LinkCounters& c) {
  // The first window opens at the first update: opened at the clock's zero it would divide the
  // first second's bytes by the machine's uptime.
  if (!window_open_) {
    window_open_ = true;
    window_start_ = now;
    window_in_ = c.bytes_in;
    window_out_ = c.bytes_out;
    return;
  }
  if (now - window_start_ < std::chrono::seconds(1)) return;
  const double s = runtime::ToSeconds(now - window_start_);
  rx_Bps_ = static_cast<double>(c.bytes_in - window_in_) / s;
  tx_Bps_ = static_cast<double>(c.bytes_out - window_out_) / s;
  window_in_ = c.bytes_in;
  window_out_ = c.bytes_out;
  window_start_ = now;
}

msg::BoardStatus MakeBoardStatus(runtime::Time now, const LinkState& link, const LinkRate& rate,
                                 const runtime::SampleWindow& chain_latency_us, const BridgeFigures& bridge) {
  msg::BoardStatus st{};
  st.header.sample_stamp_ns = now.ns;
  st.refused_topics = link.refused_topics;
  st.bridge_restarts = bridge.restarts;
  st.command_gap_s = bridge.command_gap_s;
  st.link_up = link.connected;
  st.armed = link.arm.armed;
  st.arm_state_known = link.arm.known;
  st.force_landing = link.arm.landing;
  st.last_ack = link.arm.last_ack;
  st.ack_valid = link.arm.ack_valid;
  st.rx_Bps = rate.rx_Bps();
  st.tx_Bps = rate.tx_Bps();
  st.frames = link.decoder.frames;
  st.checksum_errors = link.decoder.header_checksum_errors + link.decoder.body_checksum_errors;
  st.garbage_bytes = link.decoder.garbage_bytes;
  st.reconnects = link.counters.reconnects;
  st.chain_latency_count = static_cast<uint32_t>(chain_latency_us.total());
  st.chain_latency_p50_us = chain_latency_us.Quantile(0.5);
  st.chain_latency_p99_us = chain_latency_us.Quantile(0.99);
  st.chain_latency_max_us = chain_latency_us.max();
  // A refused topic first: it keeps the board from being armed at all.
  const std::string& error = link.first_refusal.empty() ? bridge.attitude_error : link.first_refusal;
  std::snprintf(st.last_error, sizeof st.last_error, "%s", error.c_str());
  return st;
}

std::string LinkSummary(const LinkState& link, const LinkRate& rate, int64_t baud, const std::string& attitude_error) {
  // Utilisation against the line rate (10 bits per byte).
  const double line_Bps = static_cast<double>(baud) / 10.0;
  char buf[200];
  std::snprintf(
      buf, sizeof buf,
      "%s rx %.1f kB/s (%.0f%%) tx %.1f kB/s (%.0f%%) frames %llu crc_err %llu reconnects %llu dropped %llu",
      link.connected ? "linked" : "no link", rate.rx_Bps() * 1e-3, 100.0 * rate.rx_Bps() / line_Bps,
      rate.tx_Bps() * 1e-3, 100.0 * rate.tx_Bps() / line_Bps, static_cast<unsigned long long>(link.decoder.frames),
      static_cast<unsigned long long>(link.decoder.header_checksum_errors + link.decoder.body_checksum_errors),
      static_cast<unsigned long long>(link.counters.reconnects),
      static_cast<unsigned long long>(link.counters.dropped_samples));
  return attitude_error.empty() ? std::string(buf) : std::string(buf) + "; " + attitude_error;
}

}  // namespace delta::spinal_bridge
