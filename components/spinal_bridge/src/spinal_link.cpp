#include "delta/spinal_bridge/spinal_link.hpp"

#include <cerrno>
#include <chrono>
#include <cstring>

#include <sys/eventfd.h>
#include <unistd.h>

#include "delta/core/error.hpp"
#include "delta/spinal/ros_msgs.hpp"
#include "delta/spinal/spinal_msgs.hpp"
#include "delta/spinal_bridge/board_decoding.hpp"

namespace delta::spinal_bridge {

using namespace std::chrono_literals;
using namespace delta::spinal;

namespace {

constexpr size_t kMaxQueued = 64;  // per stream; older samples are dropped (and counted) beyond it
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

template <class T>
void Push(std::deque<T>& q, T v, uint64_t& dropped) {
  if (q.size() == kMaxQueued) {
    q.pop_front();
    ++dropped;
  }
  q.push_back(std::move(v));
}

}  // namespace

SpinalLink::SpinalLink(std::shared_ptr<spdlog::logger> log) : log_(std::move(log)) {
  host_ = std::make_unique<RosserialHost>([log = log_](const std::string& e) { log->warn("{}", e); });
  SubscribeBoardTopics();
}

SpinalLink::~SpinalLink() {
  stop_.store(true);
  WakeIo();
  if (io_.joinable()) io_.join();
  if (io_wake_fd_ >= 0) close(io_wake_fd_);
}

void SpinalLink::SubscribeBoardTopics() {
  host_->Subscribe("imu", [this](const AnnouncedTopic& t, std::span<const uint8_t> p) {
    msg::ImuSample s = DecodeImu(t.variant, p);
    // The chain latency starts here, at receipt of the bytes (not at the tick publishing it).
    s.header.sample_stamp_ns = rx_stamp_ns_;
    {
      std::lock_guard l(mu_);
      Push(imu_in_, s, counters_.dropped_samples);
    }
    // Publish now rather than at the next 400 Hz tick (up to 2.5 ms later).
    RequestRun();
  });
  host_->Subscribe("servo/states", [this](const AnnouncedTopic&, std::span<const uint8_t> p) {
    msg::ServoStates s = DecodeServoStates(p);
    std::lock_guard l(mu_);
    Push(servo_in_, s, counters_.dropped_samples);
  });
  host_->Subscribe("battery_voltage_status", [this](const AnnouncedTopic&, std::span<const uint8_t> p) {
    msg::BatteryState b{};
    b.voltage_V = Deserialize<Float32>(p).data;
    b.voltage_valid = true;
    std::lock_guard l(mu_);
    Push(battery_in_, b, counters_.dropped_samples);
  });
  host_->Subscribe("flight_config_ack", [this](const AnnouncedTopic&, std::span<const uint8_t> p) {
    const uint8_t cmd = Deserialize<UInt8>(p).data;
    std::lock_guard l(mu_);
    // A force-landing board is still armed (it descends at its landing thrust): only ARM_OFF's
    // ack says disarmed. Taking FORCE_LANDING's for one left the board armed at 3 x 5 N on the
    // floor while the host reported it disarmed (no ARM_OFF was ever sent).
    if (cmd == FlightConfigCmd::kArmOn) arm_.armed = true;
    if (cmd == FlightConfigCmd::kArmOff) arm_.armed = false;
    if (cmd == FlightConfigCmd::kArmOn || cmd == FlightConfigCmd::kArmOff) arm_.known = true;
    if (cmd == FlightConfigCmd::kForceLanding) arm_.armed = arm_.known = true;
    arm_.landing = cmd == FlightConfigCmd::kForceLanding;
    arm_.last_ack = cmd;
    arm_.ack_valid = true;
  });
}

void SpinalLink::Start(LinkConfig config) {
  config_ = std::move(config);
  if (config_.lockstep) {
    OpenForLockstep();
    return;
  }
  io_wake_fd_ = eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (io_wake_fd_ < 0) throw std::runtime_error(std::string("spinal_bridge: eventfd: ") + std::strerror(errno));
  io_ = std::thread([this] { IoLoop(); });
}

void SpinalLink::OpenForLockstep() {
  // The simulator creates its pty link when it starts, maybe after this process: wait for it
  // (as for a USB device that enumerates late) instead of failing on the first try.
  std::string error;
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(config_.device_wait_s);
  bool opened = false, said = false;
  while (!(opened = ls_port_.Open(config_.device, config_.baud, &error)) && std::chrono::steady_clock::now() < until) {
    if (!said) log_->info("waiting up to {} s for serial device '{}'", config_.device_wait_s, config_.device);
    said = true;
    std::this_thread::sleep_for(20ms);
  }
  if (!opened) {
    throw core::ConfigError("spinal_bridge (lockstep): " + error + " (waited " + std::to_string(config_.device_wait_s) +
                            " s)");
  }
  LockstepWrite(host_->SyncQuery());
}

void SpinalLink::Service(runtime::Time now) {
  if (!config_.lockstep || ls_pending_.empty()) return;
  // The time reply carries simulated time, so that the board's stamps are reproducible too.
  const Ros1Time sim_time{static_cast<uint32_t>(now.ns / 1'000'000'000), static_cast<uint32_t>(now.ns % 1'000'000'000)};
  std::vector<uint8_t> reply;
  {
    std::lock_guard h(host_mu_);
    rx_stamp_ns_ = now.ns;
    reply = host_->OnBytes(ls_pending_, now.ns, sim_time);
  }
  ls_pending_.clear();
  LockstepWrite(reply);
  std::lock_guard l(mu_);
  connected_ = true;
}

BoardData SpinalLink::Take(size_t max_imu) {
  BoardData d;
  std::lock_guard l(mu_);
  while (!imu_in_.empty() && d.imu.size() < max_imu) {
    d.imu.push_back(imu_in_.front());
    imu_in_.pop_front();
  }
  if (!servo_in_.empty()) d.servos = servo_in_.back();
  if (!battery_in_.empty()) d.battery = battery_in_.back();
  servo_in_.clear();
  battery_in_.clear();
  return d;
}

bool SpinalLink::Negotiated() const {
  std::lock_guard h(host_mu_);
  return host_->FindSubscriber("four_axes/command") != nullptr;
}

void SpinalLink::Flush() {
  std::vector<std::vector<uint8_t>> out;
  {
    std::lock_guard l(mu_);
    if (!config_.lockstep) {
      // The I/O thread sleeps in poll() for up to 2 ms: wake it, so the frames go out now.
      if (!outbox_.empty()) WakeIo();
      return;
    }
    out.swap(outbox_);
  }
  for (const auto& f : out) LockstepWrite(f);
}

LinkState SpinalLink::State() const {
  LinkState s;
  {
    std::lock_guard h(host_mu_);
    s.decoder = host_->decoder_stats();
    s.refused_topics = static_cast<uint32_t>(host_->refusals().size());
    if (!host_->refusals().empty()) s.first_refusal = host_->refusals().begin()->second;
  }
  std::lock_guard l(mu_);
  s.connected = connected_;
  s.arm = arm_;
  s.counters = counters_;
  return s;
}

void SpinalLink::LockstepWrite(const std::vector<uint8_t>& bytes) {
  if (bytes.empty()) return;
  ls_port_.Write(bytes);
  ls_out_ += bytes.size();
  std::lock_guard l(mu_);
  counters_.bytes_out += bytes.size();
}

void SpinalLink::LockstepWait(const std::map<std::string, uint64_t>& expected) {
  if (!config_.lockstep) return;
  const auto it = expected.find("serial:" + config_.device + ":to_host");
  const uint64_t want = it == expected.end() ? 0 : it->second;
  const auto deadline = std::chrono::steady_clock::now() + 2s;
  uint8_t buf[4096];
  while (ls_in_ < want && std::chrono::steady_clock::now() < deadline) {
    // Exactly the announced bytes: anything beyond belongs to a later step.
    const size_t room = static_cast<size_t>(std::min<uint64_t>(sizeof buf, want - ls_in_));
    const long n = ls_port_.Read(std::span(buf, room), 2);
    if (n < 0) break;
    ls_pending_.insert(ls_pending_.end(), buf, buf + n);
    ls_in_ += static_cast<uint64_t>(n);
  }
  if (ls_in_ < want) log_->error("lockstep: {} of {} serial bytes arrived; the run is not reproducible", ls_in_, want);
}

void SpinalLink::AddLockstepCounts(std::map<std::string, uint64_t>& written) const {
  if (config_.lockstep) written["serial:" + config_.device + ":to_board"] = ls_out_;
}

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
