#pragma once
// The board's serial link: the device (opened, and re-opened when it is lost), the rosserial host
// (negotiation, time replies, typed frames) and the decoded board data waiting for the bridge's
// step. The bridge component only takes data out and puts frames in.
//
// Real time: an I/O thread of its own serves the port (never an executor), queues decoded
// samples, asks the runtime for a run when an IMU sample arrives, and writes the queued frames as
// soon as Flush() wakes it. Lockstep (simulated time): the port is served on the executor thread,
// exactly the bytes the simulator announced are read (LockstepWait), parsed in Service() with
// simulated time in the time replies, and the bytes written are reported in the step's ack, so
// that a run is reproducible.
#include <atomic>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <spdlog/logger.h>

#include "delta/msg/messages.hpp"
#include "delta/runtime/external_io.hpp"
#include "delta/runtime/time.hpp"
#include "delta/spinal_bridge/rosserial_host.hpp"
#include "delta/spinal_bridge/serial_port.hpp"

namespace delta::spinal_bridge {

struct LinkConfig {
  std::string device;
  int baud = 921600;
  double reconnect_period_s = 0.5;
  double device_wait_s = 5.0;  // lockstep: how long Start() waits for the device to appear
  bool lockstep = false;
};

struct LinkCounters {
  uint64_t opens = 0, reconnects = 0, bytes_in = 0, bytes_out = 0, dropped_samples = 0;
};

// The board's arm state as its flight_config acks say it.
struct BoardArmState {
  bool armed = false;    // FORCE_LANDING counts as armed: the board descends at its landing thrust
  bool known = false;    // an ack since this link (re)connected
  bool landing = false;  // the last ack was FORCE_LANDING's
  uint8_t last_ack = 0;
  bool ack_valid = false;
};

struct LinkState {
  bool connected = false;
  BoardArmState arm;
  LinkCounters counters;
  spinal::DecoderStats decoder;
  uint32_t refused_topics = 0;
  std::string first_refusal;  // why the first refused topic was refused ("" if none)
};

// What the board sent since the last Take(): IMU samples in order, the latest servo and battery states.
struct BoardData {
  std::vector<msg::ImuSample> imu;
  std::optional<msg::ServoStates> servos;
  std::optional<msg::BatteryState> battery;
};

class SpinalLink final : public runtime::ExternalIo {
 public:
  explicit SpinalLink(std::shared_ptr<spdlog::logger> log);
  ~SpinalLink() override;
  SpinalLink(const SpinalLink&) = delete;
  SpinalLink& operator=(const SpinalLink&) = delete;

  // Real time: starts the I/O thread. Lockstep: waits up to device_wait_s for the device, opens
  // it and sends the sync query; throws core::ConfigError when it does not appear. Once.
  void Start(LinkConfig config);
  // Lockstep: parses the bytes LockstepWait read, answering time requests with `now`.
  void Service(runtime::Time now);
  // Takes the decoded data out (at most `max_imu` IMU samples; the rest wait for the next call).
  BoardData Take(size_t max_imu);
  // True once the board has announced the subscriber that takes rotor commands.
  bool Negotiated() const;
  // Queues a frame for board subscriber `topic`; a topic the board did not announce (or with
  // another type) is reported through the host's error sink and sends nothing.
  template <spinal::Ros1Message T>
  void Send(const std::string& topic, const T& message) {
    std::lock_guard h(host_mu_);
    auto frame = host_->Publish(topic, message);
    std::lock_guard l(mu_);
    if (frame) outbox_.push_back(std::move(*frame));
  }
  // Writes the queued frames now (lockstep) or wakes the I/O thread to write them (real time).
  void Flush();
  LinkState State() const;

  void LockstepWait(const std::map<std::string, uint64_t>& expected) override;
  void AddLockstepCounts(std::map<std::string, uint64_t>& written) const override;

 private:
  void SubscribeBoardTopics();
  void OpenForLockstep();
  void LockstepWrite(const std::vector<uint8_t>& bytes);
  void IoLoop();
  bool ReopenIfLost(SerialPort& port, int64_t now, int64_t& last_attempt, bool& was_open);
  void WakeIo();

  LinkConfig config_;
  std::shared_ptr<spdlog::logger> log_;
  std::unique_ptr<RosserialHost> host_;
  mutable std::mutex host_mu_;  // guards host_ and rx_stamp_ns_; taken before mu_ (its handlers take mu_)
  mutable std::mutex mu_;       // guards the queues, the outbox and the link state
  int64_t rx_stamp_ns_ = 0;     // receipt time of the bytes being parsed
  std::deque<msg::ImuSample> imu_in_;
  std::deque<msg::ServoStates> servo_in_;
  std::deque<msg::BatteryState> battery_in_;
  std::vector<std::vector<uint8_t>> outbox_;
  BoardArmState arm_;
  bool connected_ = false;
  LinkCounters counters_;

  // Lockstep: used on the executor thread only.
  SerialPort ls_port_;
  std::vector<uint8_t> ls_pending_;
  uint64_t ls_in_ = 0, ls_out_ = 0;

  // Real time.
  int io_wake_fd_ = -1;  // eventfd: a frame is waiting in outbox_
  std::atomic<bool> stop_{false};
  std::thread io_;
};

}  // namespace delta::spinal_bridge
