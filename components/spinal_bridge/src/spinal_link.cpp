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

}  // namespace delta::spinal_bridge
