#pragma once
// What the bridge reports about the link: the BoardStatus message (10 Hz) and the one-line
// summary in its heartbeat, with the link utilisation over the last second.
#include <cstdint>
#include <string>

#include "delta/msg/messages.hpp"
#include "delta/runtime/stats.hpp"
#include "delta/runtime/time.hpp"
#include "delta/spinal_bridge/spinal_link.hpp"

namespace delta::spinal_bridge {

// Bytes per second both ways, over windows of at least one second; 0 until the first window closes.
class LinkRate {
 public:
  void Update(runtime::Time now, const LinkCounters& c);
  double rx_Bps() const { return rx_Bps_; }
  double tx_Bps() const { return tx_Bps_; }

 private:
  bool window_open_ = false;
  runtime::Time window_start_{};
  uint64_t window_in_ = 0, window_out_ = 0;
  double rx_Bps_ = 0, tx_Bps_ = 0;
};

// The bridge's own figures beside the link's state.
struct BridgeFigures {
  uint32_t restarts = 0;        // of this bridge process, from the launcher
  double command_gap_s = -1.0;  // the board's time without commands before this bridge's first (-1: none yet)
  std::string attitude_error;   // the last board-loop value that did not fit the board's format
};

msg::BoardStatus MakeBoardStatus(runtime::Time now, const LinkState& link, const LinkRate& rate,
                                 const runtime::SampleWindow& chain_latency_us, const BridgeFigures& bridge);
std::string LinkSummary(const LinkState& link, const LinkRate& rate, int64_t baud, const std::string& attitude_error);

}  // namespace delta::spinal_bridge
