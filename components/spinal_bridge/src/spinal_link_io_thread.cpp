// SpinalLink in real time: the I/O thread that serves the serial device.
#include <chrono>

#include <unistd.h>

#include "delta/spinal_bridge/spinal_link.hpp"

namespace delta::spinal_bridge {

using namespace std::chrono_literals;
using spinal::Ros1Time;

namespace {

constexpr int64_t kLinkTimeoutNs = 3'000'000'000;

int64_t MonotonicNs() {
  // The I/O thread ages partial frames and detects link loss on wall time: it is real I/O.
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

Ros1Time WallTime() {
  const auto ns =
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
  return Ros1Time{static_cast<uint32_t>(ns / 1'000'000'000), static_cast<uint32_t>(ns % 1'000'000'000)};
}

}  // namespace

void SpinalLink::WakeIo() {
  if (io_wake_fd_ < 0) return;
  const uint64_t one = 1;
  const ssize_t n = write(io_wake_fd_, &one, sizeof one);
  (void)n;  // a full counter already means a pending wake-up
}

// Opens the device when it is closed (at most once per reconnect period) and negotiates; returns
// whether the port is open now.
bool SpinalLink::ReopenIfLost(SerialPort& port, int64_t now, int64_t& last_attempt, bool& was_open) {
  if (port.is_open()) return true;
  if (was_open) {
    log_->error("serial '{}' lost; reconnecting every {:.2f} s", config_.device, config_.reconnect_period_s);
    was_open = false;
    std::lock_guard l(mu_);
    connected_ = false;
    // Whatever the board does now is not known until it acknowledges again.
    arm_.known = false;
  }
  if (now - last_attempt < static_cast<int64_t>(config_.reconnect_period_s * 1e9)) {
    std::this_thread::sleep_for(10ms);
    return false;
  }
  last_attempt = now;
  std::string error;
  if (!port.Open(config_.device, config_.baud, &error)) return false;
  {
    std::lock_guard l(mu_);
    if (counters_.opens++ > 0) ++counters_.reconnects;
  }
  log_->info("serial '{}' open at {} baud; negotiating", config_.device, config_.baud);
  was_open = true;
  std::vector<uint8_t> query;
  {
    std::lock_guard h(host_mu_);
    query = host_->SyncQuery();
  }
  port.Write(query);
  return true;
}

void SpinalLink::IoLoop() {
  SerialPort port;
  int64_t last_attempt = -1'000'000'000'000, last_query = 0;
  bool was_open = false;
  std::vector<uint8_t> buf(4096);
  std::vector<std::vector<uint8_t>> out;
  while (!stop_.load()) {
    const int64_t now = MonotonicNs();
    if (!port.is_open()) {
      if (!ReopenIfLost(port, now, last_attempt, was_open)) continue;
      last_query = now;
    }
    const long n = port.Read(std::span(buf), 2, io_wake_fd_);
    if (n < 0) continue;
    std::unique_lock host_lock(host_mu_);
    rx_stamp_ns_ = MonotonicNs();
    if (n > 0) {
      const auto reply = host_->OnBytes(std::span<const uint8_t>(buf.data(), static_cast<size_t>(n)), now, WallTime());
      if (!reply.empty()) port.Write(reply);
    }
    const bool connected = host_->Connected(now, kLinkTimeoutNs);
    std::vector<uint8_t> query;
    // The board answers a sync query with a time request; without one for 3 s, ask again.
    if (!connected && now - last_query > kLinkTimeoutNs) {
      query = host_->SyncQuery();
      last_query = now;
    }
    host_lock.unlock();
    if (!query.empty()) port.Write(query);
    {
      std::lock_guard l(mu_);
      out.swap(outbox_);
      counters_.bytes_in += static_cast<uint64_t>(std::max(0L, n));
      connected_ = connected;
    }
    for (const auto& f : out) {
      port.Write(f);
      std::lock_guard l(mu_);
      counters_.bytes_out += f.size();
    }
    out.clear();
  }
}

}  // namespace delta::spinal_bridge
