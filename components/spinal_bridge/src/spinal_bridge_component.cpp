#include "delta/spinal_bridge/spinal_bridge_component.hpp"

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <thread>

#include <sys/eventfd.h>
#include <unistd.h>

#include "delta/runtime/logging.hpp"
#include "delta/spinal/fixed_point.hpp"
#include "delta/spinal/ros_msgs.hpp"
#include "delta/spinal/servo_codec.hpp"
#include "delta/spinal/spinal_msgs.hpp"

namespace delta::spinal_bridge {

using namespace std::chrono_literals;
using namespace delta::spinal;

namespace {

constexpr size_t kMaxQueued = 64;  // per stream; older samples are dropped (and counted) beyond it

int64_t MonotonicNs() {
  // The I/O thread ages partial frames and detects link loss on wall time: it is real I/O.
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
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

SpinalBridgeComponent::SpinalBridgeComponent() = default;

SpinalBridgeComponent::~SpinalBridgeComponent() {
  stop_.store(true);
  WakeIo();
  if (io_.joinable()) io_.join();
  if (io_wake_fd_ >= 0) close(io_wake_fd_);
}

void SpinalBridgeComponent::WakeIo() {
  if (io_wake_fd_ < 0) return;
  const uint64_t one = 1;
  const ssize_t n = write(io_wake_fd_, &one, sizeof one);
  (void)n;  // a full counter already means a pending wake-up
}

void SpinalBridgeComponent::Declare(runtime::Declarations& d) {
  command_ =
      &d.Input<msg::ActuatorCommand>("command", msg::topic::kBoardCommand, {.required = false, .max_age = 200ms});
  imu_ = &d.Output<msg::ImuSample>("imu", msg::topic::kImu);
  servos_ = &d.Output<msg::ServoStates>("servo_states", msg::topic::kServoStates);
  battery_ = &d.Output<msg::BatteryState>("battery", msg::topic::kBattery);
  status_ = &d.Output<msg::BoardStatus>("status", msg::topic::kBoardStatus);
  device_ = d.Parameter<std::string>("device", "/dev/ttyACM0", {.description = "serial device (or pty) of the board"});
  baud_ = d.Parameter<int64_t>("baud", 921600,
                               {.unit = "baud", .min = 115200.0, .max = 1000000.0, .description = "serial speed"});
  reconnect_s_ =
      d.Parameter<double>("reconnect_period_s", 0.5,
                          {.unit = "s", .min = 0.05, .max = 10.0, .description = "retry period of a lost device"});
  max_thrust_N_ = d.Parameter<double>("motor.max_thrust_N", 26.5,
                                      {.unit = "N", .min = 1.0, .max = 100.0, .description = "motor_info max thrust"});
  min_pwm_ = d.Parameter<double>("motor.min_pwm", 0.55, {.min = 0.0, .max = 1.0, .description = "duty at zero thrust"});
  max_pwm_ = d.Parameter<double>("motor.max_pwm", 0.9, {.min = 0.0, .max = 1.0, .description = "duty limit"});
  force_landing_thrust_N_ =
      d.Parameter<double>("motor.force_landing_thrust_N", 5.0,
                          {.unit = "N", .min = 0.0, .max = 50.0, .description = "board force-landing floor"});
  voltage_V_ =
      d.Parameter<double>("motor.reference_voltage_V", 25.2,
                          {.unit = "V", .min = 5.0, .max = 60.0, .description = "voltage of the PWM polynomial"});
  polynomial_ =
      d.Parameter<std::vector<double>>("motor.polynomial", {53.289280, 29.914980, -17.370407, 6.7802379, -0.95246872},
                                       {.description = "pwm[%] = sum p_k (thrust/10)^k (9-inch props, 6S)"});
  lockstep_ = d.Parameter<bool>(
      "lockstep", false, {.description = "serial I/O in the step, counted in the lockstep acks (simulated time)"});
  device_wait_s_ = d.Parameter<double>("device_wait_s", 5.0,
                                       {.unit = "s",
                                        .min = 0.0,
                                        .max = 120.0,
                                        .description = "lockstep: how long to wait for the serial device to appear"});
  d.Step("bridge", [this](const runtime::TickContext& c) { return Tick(c); }, {.period = 2500us});
}

void SpinalBridgeComponent::Configure() {
  if (polynomial_().size() != 5) throw runtime::ConfigError("spinal_bridge: motor.polynomial needs 5 coefficients");
  if (!(max_pwm_() > min_pwm_())) throw runtime::ConfigError("spinal_bridge: motor.max_pwm must exceed motor.min_pwm");
  auto log = runtime::MakeLogger("spinal_bridge");
  // Set by `delta launch` on a restart: how often, and when the previous process ended (the
  // board has been without commands since then).
  const char* restarts = std::getenv("DELTA_RESTART_COUNT");
  const char* previous_exit = std::getenv("DELTA_PREVIOUS_EXIT_NS");
  restarts_ = restarts ? static_cast<uint32_t>(std::strtoul(restarts, nullptr, 10)) : 0;
  gap_from_ns_ = previous_exit ? std::strtoll(previous_exit, nullptr, 10) : MonotonicNs();
  if (restarts_ > 0)
    log->warn("restart {} of this bridge: the board's arm state is unknown until it acknowledges a command", restarts_);
  host_ = std::make_unique<RosserialHost>([log](const std::string& e) { log->warn("{}", e); });
  host_->Subscribe("imu", [this](const AnnouncedTopic& t, std::span<const uint8_t> p) {
    msg::ImuSample s{};
    if (t.variant == "delta-fork") {
      const auto m = Deserialize<ImuDelta>(p);
      for (int k = 0; k < 3; ++k) {
        s.acc_mps2[k] = m.acc_data[static_cast<size_t>(k)];
        s.gyro_radps[k] = m.gyro_data[static_cast<size_t>(k)];
        s.mag_uT[k] = m.mag_data[static_cast<size_t>(k)];
        s.gravity_body[k] = m.angles[static_cast<size_t>(k)];
      }
      s.gravity_valid = true;
    } else {
      const auto m = Deserialize<ImuMaster>(p);
      for (int k = 0; k < 3; ++k) {
        s.acc_mps2[k] = m.acc[static_cast<size_t>(k)];
        s.gyro_radps[k] = m.gyro[static_cast<size_t>(k)];
        s.mag_uT[k] = m.mag[static_cast<size_t>(k)];
      }
      s.gravity_valid = false;  // master firmware sends a quaternion instead
    }
    s.acc_valid = s.gyro_valid = s.mag_valid = true;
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
    const auto m = Deserialize<spinal::ServoStates>(p);
    msg::ServoStates s{};
    for (const auto& sv : m.servos) {
      if (s.count == msg::kMaxServos) break;
      auto& o = s.servos[s.count++];
      const bool joint = sv.index % 2 == 1;
      o.index = sv.index;
      o.kind = joint ? delta_msg_SERVO_JOINT : delta_msg_SERVO_GIMBAL;
      o.link = static_cast<uint8_t>(sv.index / 2);
      o.angle_rad = (joint ? JointServoCodec() : GimbalServoCodec()).ToRad(sv.angle);
      o.velocity_valid = false;
      o.load_frac = sv.load * 1e-3;  // the servo reports load in 0.1 % of stall
      o.temperature_C = sv.temp;
      o.error_code = sv.error;
    }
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
    if (cmd == FlightConfigCmd::kArmOn) board_armed_ = true;
    if (cmd == FlightConfigCmd::kArmOff) board_armed_ = false;
    if (cmd == FlightConfigCmd::kArmOn || cmd == FlightConfigCmd::kArmOff) board_arm_known_ = true;
    if (cmd == FlightConfigCmd::kForceLanding) board_armed_ = board_arm_known_ = true;
    board_landing_ = cmd == FlightConfigCmd::kForceLanding;
    last_ack_ = cmd;
    ack_valid_ = true;
  });
  if (lockstep_()) {
    // The simulator creates its pty link when it starts, maybe after this process: wait for it
    // (as for a USB device that enumerates late) instead of failing on the first try.
    std::string error;
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(device_wait_s_());
    bool opened = false, said = false;
    while (!(opened = ls_port_.Open(device_(), static_cast<int>(baud_()), &error)) &&
           std::chrono::steady_clock::now() < until) {
      if (!said)
        runtime::MakeLogger("spinal_bridge")
            ->info("waiting up to {} s for serial device '{}'", device_wait_s_(), device_());
      said = true;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    if (!opened)
      throw runtime::ConfigError("spinal_bridge (lockstep): " + error + " (waited " + std::to_string(device_wait_s_()) +
                                 " s)");
    LockstepWrite(host_->SyncQuery());
    return;
  }
  io_wake_fd_ = eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (io_wake_fd_ < 0) throw std::runtime_error(std::string("spinal_bridge: eventfd: ") + std::strerror(errno));
  io_ = std::thread([this] { IoLoop(); });
}

void SpinalBridgeComponent::LockstepWrite(const std::vector<uint8_t>& bytes) {
  if (bytes.empty()) return;
  ls_port_.Write(bytes);
  ls_out_ += bytes.size();
  std::lock_guard l(mu_);
  counters_.bytes_out += bytes.size();
}

void SpinalBridgeComponent::LockstepWait(const std::map<std::string, uint64_t>& expected) {
  if (!lockstep_()) return;
  const auto it = expected.find("serial:" + device_() + ":to_host");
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
  if (ls_in_ < want)
    runtime::MakeLogger("spinal_bridge")
        ->error("lockstep: {} of {} serial bytes arrived; the run is not reproducible", ls_in_, want);
}

void SpinalBridgeComponent::AddLockstepCounts(std::map<std::string, uint64_t>& written) const {
  if (lockstep_()) written["serial:" + device_() + ":to_board"] = ls_out_;
}

void SpinalBridgeComponent::Queue(std::vector<uint8_t> frame) {
  std::lock_guard l(mu_);
  outbox_.push_back(std::move(frame));
}

void SpinalBridgeComponent::IoLoop() {
  auto log = runtime::MakeLogger("spinal_bridge");
  SerialPort port;
  int64_t last_attempt = -1'000'000'000'000, last_query = 0;
  bool was_open = false;
  std::vector<uint8_t> buf(4096);
  std::vector<std::vector<uint8_t>> out;
  while (!stop_.load()) {
    const int64_t now = MonotonicNs();
    if (!port.is_open()) {
      if (was_open) {
        log->error("serial '{}' lost; reconnecting every {:.2f} s", device_(), reconnect_s_());
        was_open = false;
        std::lock_guard l(mu_);
        connected_ = false;
        // Whatever the board does now is not known until it acknowledges again.
        board_arm_known_ = false;
      }
      if (now - last_attempt < static_cast<int64_t>(reconnect_s_() * 1e9)) {
        std::this_thread::sleep_for(10ms);
        continue;
      }
      last_attempt = now;
      std::string error;
      if (!port.Open(device_(), static_cast<int>(baud_()), &error)) continue;
      {
        std::lock_guard l(mu_);
        if (counters_.opens++ > 0) ++counters_.reconnects;
      }
      log->info("serial '{}' open at {} baud; negotiating", device_(), baud_());
      was_open = true;
      std::vector<uint8_t> query;
      {
        std::lock_guard h(host_mu_);
        query = host_->SyncQuery();
      }
      port.Write(query);
      last_query = now;
    }
    const long n = port.Read(std::span(buf), 2, io_wake_fd_);
    if (n < 0) continue;
    std::unique_lock host_lock(host_mu_);
    rx_stamp_ns_ = MonotonicNs();
    if (n > 0) {
      const auto reply = host_->OnBytes(std::span<const uint8_t>(buf.data(), static_cast<size_t>(n)), now, [] {
        const auto wall = std::chrono::system_clock::now().time_since_epoch();
        const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(wall).count();
        return Ros1Time{static_cast<uint32_t>(ns / 1'000'000'000), static_cast<uint32_t>(ns % 1'000'000'000)};
      }());
      if (!reply.empty()) port.Write(reply);
    }
    const bool connected = host_->Connected(now, 3'000'000'000);
    std::vector<uint8_t> query;
    // The board answers a sync query with a time request; without one for 3 s, ask again.
    if (!connected && now - last_query > 3'000'000'000) {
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

void SpinalBridgeComponent::SendCommand(const msg::ActuatorCommand& c, const runtime::TickContext& ctx) {
  // Only allocator output carries an IMU stamp; the supervisor's own ground commands do not.
  const bool from_chain = c.allocator == delta_msg_ALLOC_FLIGHT || c.allocator == delta_msg_ALLOC_GROUND;
  // A repeated command (the supervisor's watchdog re-sending the last one) is not a new measurement.
  const bool fresh = c.header.sample_stamp_ns != last_chain_stamp_ns_;
  last_chain_stamp_ns_ = c.header.sample_stamp_ns;
  if (from_chain && fresh && c.header.sample_stamp_ns > 0 && c.header.sample_stamp_ns <= ctx.now.ns)
    chain_latency_us_.Add(static_cast<double>(ctx.now.ns - c.header.sample_stamp_ns) * 1e-3);
  bool armed, known;
  {
    std::lock_guard l(mu_);
    armed = board_armed_;
    known = board_arm_known_;
  }
  // Frames are built here, under host_mu_ (the I/O thread renegotiates the topic table).
  auto publish = [this](auto make) {
    std::lock_guard h(host_mu_);
    auto f = make(*host_);
    std::lock_guard l(mu_);
    if (f) outbox_.push_back(std::move(*f));
  };
  if (c.armed && !armed) {
    // The firmware arms only after uav_info and motor_info; ARM_ON is repeated until acknowledged.
    const auto uav = UavInfo{c.rotor_count, UavInfo::kDrone, 2};
    PwmInfo pwm{static_cast<float>(min_pwm_()),
                static_cast<float>(max_pwm_()),
                0.0f,
                static_cast<float>(force_landing_thrust_N_()),
                MotorInfo::kPolynominalMode,
                {}};
    MotorInfo mi{static_cast<float>(voltage_V_()), static_cast<float>(max_thrust_N_()), {}};
    for (size_t k = 0; k < 5; ++k) mi.polynominal[k] = static_cast<float>(polynomial_()[k]);
    pwm.motor_info.push_back(mi);
    publish([&](RosserialHost& h) { return h.Publish("uav_info", uav); });
    publish([&](RosserialHost& h) { return h.Publish("motor_info", pwm); });
    publish([&](RosserialHost& h) { return h.Publish("flight_config_cmd", FlightConfigCmd{FlightConfigCmd::kArmOn}); });
  } else if (!c.armed && (armed || !known) && ctx.now.ns - last_arm_off_ns_ >= kArmOffRepeatNs) {
    // Disarmed is a level, not an edge: while the supervisor says disarmed and the board has not
    // acknowledged ARM_OFF (after a start or a restart of this bridge, or armed), ARM_OFF is sent
    // again at 2 Hz; a disarmed Spinal just acknowledges it.
    last_arm_off_ns_ = ctx.now.ns;
    publish(
        [&](RosserialHost& h) { return h.Publish("flight_config_cmd", FlightConfigCmd{FlightConfigCmd::kArmOff}); });
  }
  FourAxisCommand f;
  for (int i = 0; i < c.rotor_count; ++i) f.base_thrust.push_back(c.armed ? static_cast<float>(c.thrust_N[i]) : 0.0f);
  publish([&](RosserialHost& h) { return h.Publish("four_axes/command", f); });
  ServoControlCmd s;
  for (int i = 0; i < c.rotor_count; ++i) {
    s.index.push_back(static_cast<uint8_t>(2 * i));
    s.angles.push_back(GimbalServoCodec().ToRaw(c.vectoring_rad[i]));
  }
  if (c.joint_targets_valid) {
    for (int j = 0; j < c.joint_count; ++j) {
      s.index.push_back(static_cast<uint8_t>(2 * j + 1));
      s.angles.push_back(JointServoCodec().ToRaw(c.joint_target_rad[j]));
    }
  }
  publish([&](RosserialHost& h) { return h.Publish("servo/target_states", s); });
  // Board attitude loop: gains and the allocation inverse at 50 Hz, as the original controller.
  if (ctx_now_ns_ - last_attitude_ns_ >= 20'000'000) {
    last_attitude_ns_ = ctx_now_ns_;
    std::string error;
    RollPitchYawTerm g;
    int16_t* fields[7] = {&g.roll_p, &g.roll_i, &g.roll_d, &g.pitch_p, &g.pitch_i, &g.pitch_d, &g.yaw_d};
    bool ok = true;
    for (int k = 0; k < 7 && ok; ++k) {
      const auto v = ToMilli(c.board_gains[k], "board_gains[" + std::to_string(k) + "]", &error);
      ok = v.has_value();
      if (ok) *fields[k] = *v;
    }
    if (ok) publish([&](RosserialHost& h) { return h.Publish("rpy/gain", RollPitchYawTerms{{g}}); });
    if (ok && c.torque_allocation_inv_valid) {
      TorqueAllocationMatrixInv tam;
      for (int i = 0; i < c.rotor_count && ok; ++i) {
        Vector3Int16 row;
        int16_t* axes[3] = {&row.x, &row.y, &row.z};
        for (int k = 0; k < 3 && ok; ++k) {
          const auto v = ToMilli(c.torque_allocation_inv[3 * i + k],
                                 "torque_allocation_inv[" + std::to_string(i) + "][" + std::to_string(k) + "]", &error);
          ok = v.has_value();
          if (ok) *axes[k] = *v;
        }
        tam.rows.push_back(row);
      }
      if (ok) publish([&](RosserialHost& h) { return h.Publish("torque_allocation_matrix_inv", tam); });
    }
    if (ok) publish([&](RosserialHost& h) { return h.Publish("desire_coordinate", DesireCoordDelta{}); });
    // Not sent, and reported: the board keeps its previous values.
    attitude_error_ = ok ? std::string() : error;
  }
}

runtime::StepStatus SpinalBridgeComponent::Tick(const runtime::TickContext& ctx) {
  if (!ticked_) first_tick_ = ctx.now;
  ticked_ = true;
  if (lockstep_() && !ls_pending_.empty()) {
    // The time reply carries simulated time, so that the board's stamps are reproducible too.
    const Ros1Time sim_time{static_cast<uint32_t>(ctx.now.ns / 1'000'000'000),
                            static_cast<uint32_t>(ctx.now.ns % 1'000'000'000)};
    std::vector<uint8_t> reply;
    {
      std::lock_guard h(host_mu_);
      rx_stamp_ns_ = ctx.now.ns;
      reply = host_->OnBytes(ls_pending_, ctx.now.ns, sim_time);
    }
    ls_pending_.clear();
    LockstepWrite(reply);
    std::lock_guard l(mu_);
    connected_ = true;
  }
  std::deque<msg::ImuSample> imu;
  std::deque<msg::ServoStates> servo;
  std::deque<msg::BatteryState> battery;
  {
    std::lock_guard l(mu_);
    const size_t take = runtime::OutputPort<msg::ImuSample>::kMaxPerTick;
    while (!imu_in_.empty() && imu.size() < take) {
      imu.push_back(imu_in_.front());
      imu_in_.pop_front();
    }
    servo.swap(servo_in_);
    battery.swap(battery_in_);
  }
  for (auto& s : imu) imu_->Publish(s);
  if (!servo.empty()) {
    servo.back().header.sample_stamp_ns = ctx.now.ns;
    servos_->Publish(servo.back());
  }
  if (!battery.empty()) {
    battery.back().header.sample_stamp_ns = ctx.now.ns;
    battery_->Publish(battery.back());
  }
  ctx_now_ns_ = ctx.now.ns;
  if (command_->valid(ctx.now)) {
    if (command_->updated()) {
      commanding_ = true;
      // Until the board has announced its subscribers there is nowhere to send a command: the
      // supervisor only idles then (the board cannot be armed before negotiation), so wait and
      // say so once instead of refusing every frame.
      bool negotiated;
      {
        std::lock_guard h(host_mu_);
        negotiated = host_->FindSubscriber("four_axes/command") != nullptr;
      }
      if (negotiated) {
        SendCommand(command_->value(), ctx);
        if (command_gap_s_ < 0) {
          // Lockstep measures in simulated time from the first step (reproducible); real time
          // from the previous process's exit, the span the board actually went without.
          command_gap_s_ = lockstep_() ? runtime::ToSeconds(ctx.now - first_tick_)
                                       : static_cast<double>(MonotonicNs() - gap_from_ns_) * 1e-9;
          if (ctx.log && restarts_ > 0)
            ctx.log->warn("command stream resumed after restart {}: the board went {:.3f} s without commands",
                          restarts_, command_gap_s_);
        }
        waiting_for_board_logged_ = false;
      } else if (!waiting_for_board_logged_) {
        waiting_for_board_logged_ = true;
        if (ctx.log) ctx.log->info("commands held until the board has announced its topics");
      }
    }
  } else if (commanding_) {
    // The supervisor's stream stopped: land now instead of waiting for the board's failsafe
    // (not needed when it was commanding disarmed and the board has acknowledged that).
    commanding_ = false;
    bool disarmed;
    {
      std::lock_guard l(mu_);
      disarmed = board_arm_known_ && !board_armed_;
    }
    if (disarmed && command_->has_value() && !command_->value().armed) {
      if (ctx.log) ctx.log->info("board command stream stopped (> 200 ms) with the board disarmed");
      return FinishTick(ctx);
    }
    std::lock_guard h(host_mu_);
    auto f = host_->Publish("flight_config_cmd", FlightConfigCmd{FlightConfigCmd::kForceLanding});
    std::lock_guard l(mu_);
    if (f) outbox_.push_back(std::move(*f));
    if (ctx.log) ctx.log->error("board command stream stale (> 200 ms): FORCE_LANDING sent");
  }
  return FinishTick(ctx);
}

runtime::StepStatus SpinalBridgeComponent::FinishTick(const runtime::TickContext& ctx) {
  const std::string summary = LinkSummary(ctx.now);
  if (ctx.now.ns - last_status_ns_ >= 100'000'000) {
    last_status_ns_ = ctx.now.ns;
    msg::BoardStatus st{};
    st.header.sample_stamp_ns = ctx.now.ns;
    spinal::DecoderStats ds;
    std::string refusal;
    {
      std::lock_guard h(host_mu_);
      ds = host_->decoder_stats();
      st.refused_topics = static_cast<uint32_t>(host_->refusals().size());
      if (!host_->refusals().empty()) refusal = host_->refusals().begin()->second;
    }
    st.bridge_restarts = restarts_;
    st.command_gap_s = command_gap_s_;
    std::lock_guard l(mu_);
    st.link_up = connected_;
    st.armed = board_armed_;
    st.arm_state_known = board_arm_known_;
    st.force_landing = board_landing_;
    st.last_ack = last_ack_;
    st.ack_valid = ack_valid_;
    st.rx_Bps = rx_Bps_;
    st.tx_Bps = tx_Bps_;
    st.frames = ds.frames;
    st.checksum_errors = ds.header_checksum_errors + ds.body_checksum_errors;
    st.garbage_bytes = ds.garbage_bytes;
    st.reconnects = counters_.reconnects;
    st.chain_latency_count = static_cast<uint32_t>(chain_latency_us_.total());
    st.chain_latency_p50_us = chain_latency_us_.Quantile(0.5);
    st.chain_latency_p99_us = chain_latency_us_.Quantile(0.99);
    st.chain_latency_max_us = chain_latency_us_.max();
    // A refused topic first: it keeps the board from being armed at all.
    std::snprintf(st.last_error, sizeof st.last_error, "%s", (refusal.empty() ? attitude_error_ : refusal).c_str());
    status_->Publish(st);
  }
  if (lockstep_()) {
    std::vector<std::vector<uint8_t>> out;
    {
      std::lock_guard l(mu_);
      out.swap(outbox_);
    }
    for (const auto& f : out) LockstepWrite(f);
  } else {
    bool pending;
    {
      std::lock_guard l(mu_);
      pending = !outbox_.empty();
    }
    // The I/O thread sleeps in poll() for up to 2 ms: wake it, so the command goes out now.
    if (pending) WakeIo();
  }
  return runtime::StepStatus::Ok(summary);
}

std::string SpinalBridgeComponent::LinkSummary(runtime::Time now) {
  // Link utilisation over the last second: bytes both ways against the line rate (10 bits/byte).
  LinkCounters c;
  bool connected;
  {
    std::lock_guard l(mu_);
    c = counters_;
    connected = connected_;
  }
  if (now - window_start_ >= std::chrono::seconds(1)) {
    const double s = runtime::ToSeconds(now - window_start_);
    rx_Bps_ = static_cast<double>(c.bytes_in - window_in_) / s;
    tx_Bps_ = static_cast<double>(c.bytes_out - window_out_) / s;
    window_in_ = c.bytes_in;
    window_out_ = c.bytes_out;
    window_start_ = now;
  }
  const double line_Bps = static_cast<double>(baud_()) / 10.0;
  spinal::DecoderStats ds;
  {
    std::lock_guard h(host_mu_);
    ds = host_->decoder_stats();
  }
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "%s rx %.1f kB/s (%.0f%%) tx %.1f kB/s (%.0f%%) frames %llu crc_err %llu reconnects %llu dropped %llu",
                connected ? "linked" : "no link", rx_Bps_ * 1e-3, 100.0 * rx_Bps_ / line_Bps, tx_Bps_ * 1e-3,
                100.0 * tx_Bps_ / line_Bps, static_cast<unsigned long long>(ds.frames),
                static_cast<unsigned long long>(ds.header_checksum_errors + ds.body_checksum_errors),
                static_cast<unsigned long long>(c.reconnects), static_cast<unsigned long long>(c.dropped_samples));
  return attitude_error_.empty() ? std::string(buf) : std::string(buf) + "; " + attitude_error_;
}

}  // namespace delta::spinal_bridge
