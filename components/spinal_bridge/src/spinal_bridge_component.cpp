#include "delta/spinal_bridge/spinal_bridge_component.hpp"

#include <chrono>
#include <cstdlib>

#include "delta/runtime/logging.hpp"

namespace delta::spinal_bridge {

using namespace std::chrono_literals;

namespace {

int64_t MonotonicNs() {
  // The board's time without commands across a restart is real time, as the launcher stamps it.
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace

SpinalBridgeComponent::SpinalBridgeComponent() : link_(runtime::MakeLogger("spinal_bridge")) {}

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
  d.ExternalIo(link_);
  // On each supervisor command (it goes out at once), and at 400 Hz without one: the decoded
  // board data is published and the stale-command failsafe runs when the supervisor stops.
  d.Step("bridge", [this](const runtime::TickContext& c) { return Tick(c); },
         {.period = 2500us, .trigger_input = "command"});
}

void SpinalBridgeComponent::Configure() {
  if (polynomial_().size() != 5) throw runtime::ConfigError("spinal_bridge: motor.polynomial needs 5 coefficients");
  if (!(max_pwm_() > min_pwm_())) throw runtime::ConfigError("spinal_bridge: motor.max_pwm must exceed motor.min_pwm");
  // Set by `delta launch` on a restart: how often, and when the previous process ended (the
  // board has been without commands since then).
  const char* restarts = std::getenv("DELTA_RESTART_COUNT");
  const char* previous_exit = std::getenv("DELTA_PREVIOUS_EXIT_NS");
  figures_.restarts = restarts ? static_cast<uint32_t>(std::strtoul(restarts, nullptr, 10)) : 0;
  gap_from_ns_ = previous_exit ? std::strtoll(previous_exit, nullptr, 10) : MonotonicNs();
  if (figures_.restarts > 0) {
    runtime::MakeLogger("spinal_bridge")
        ->warn("restart {} of this bridge: the board's arm state is unknown until it acknowledges a command",
               figures_.restarts);
  }
  MotorSetup motor{max_thrust_N_(), min_pwm_(), max_pwm_(), force_landing_thrust_N_(), voltage_V_(), {}};
  std::copy(polynomial_().begin(), polynomial_().end(), motor.polynomial.begin());
  frames_ = std::make_unique<CommandFrames>(link_, motor);
  link_.Start(LinkConfig{device_(), static_cast<int>(baud_()), reconnect_s_(), device_wait_s_(), lockstep_()});
}

runtime::StepStatus SpinalBridgeComponent::Tick(const runtime::TickContext& ctx) {
  if (!ticked_) first_tick_ = ctx.now;
  ticked_ = true;
  link_.Service(ctx.now);
  PublishBoardData(ctx.now);
  if (command_->valid(ctx.now)) {
    if (command_->updated()) ForwardCommand(ctx);
  } else if (commanding_) {
    OnStaleCommand(ctx);
  }
  return Report(ctx.now);
}

void SpinalBridgeComponent::PublishBoardData(runtime::Time now) {
  BoardData data = link_.Take(runtime::OutputPort<msg::ImuSample>::kMaxPerTick);
  for (const auto& s : data.imu) imu_->Publish(s);
  if (data.servos) {
    data.servos->header.sample_stamp_ns = now.ns;
    servos_->Publish(*data.servos);
  }
  if (data.battery) {
    data.battery->header.sample_stamp_ns = now.ns;
    battery_->Publish(*data.battery);
  }
}

void SpinalBridgeComponent::ForwardCommand(const runtime::TickContext& ctx) {
  commanding_ = true;
  // Until the board has announced its subscribers there is nowhere to send a command: the
  // supervisor only idles then (the board cannot be armed before negotiation), so wait and say so
  // once instead of refusing every frame.
  if (!link_.Negotiated()) {
    if (!waiting_for_board_logged_ && ctx.log) ctx.log->info("commands held until the board has announced its topics");
    waiting_for_board_logged_ = true;
    return;
  }
  const msg::ActuatorCommand& c = command_->value();
  MeasureChainLatency(c, ctx.now);
  frames_->Send(c, ctx.now.ns, link_.State().arm);
  figures_.attitude_error = frames_->attitude_error();
  NoteFirstCommand(ctx);
  waiting_for_board_logged_ = false;
}

void SpinalBridgeComponent::OnStaleCommand(const runtime::TickContext& ctx) {
  // The supervisor's stream stopped: land now instead of waiting for the board's failsafe (not
  // needed when it was commanding disarmed and the board has acknowledged that).
  commanding_ = false;
  const BoardArmState board = link_.State().arm;
  if (board.known && !board.armed && command_->has_value() && !command_->value().armed) {
    if (ctx.log) ctx.log->info("board command stream stopped (> 200 ms) with the board disarmed");
    return;
  }
  frames_->SendForceLanding();
  if (ctx.log) ctx.log->error("board command stream stale (> 200 ms): FORCE_LANDING sent");
}

void SpinalBridgeComponent::MeasureChainLatency(const msg::ActuatorCommand& c, runtime::Time now) {
  // Only allocator output carries an IMU stamp; the supervisor's own ground commands do not.
  const bool from_chain = c.allocator == delta_msg_ALLOC_FLIGHT || c.allocator == delta_msg_ALLOC_GROUND;
  // A repeated command (the supervisor's watchdog re-sending the last one) is not a new measurement.
  const bool fresh = c.header.sample_stamp_ns != last_chain_stamp_ns_;
  last_chain_stamp_ns_ = c.header.sample_stamp_ns;
  if (from_chain && fresh && c.header.sample_stamp_ns > 0 && c.header.sample_stamp_ns <= now.ns)
    chain_latency_us_.Add(static_cast<double>(now.ns - c.header.sample_stamp_ns) * 1e-3);
}

void SpinalBridgeComponent::NoteFirstCommand(const runtime::TickContext& ctx) {
  if (figures_.command_gap_s >= 0) return;
  // Lockstep measures in simulated time from the first step (reproducible); real time from the
  // previous process's exit, the span the board actually went without.
  figures_.command_gap_s = lockstep_() ? runtime::ToSeconds(ctx.now - first_tick_)
                                       : static_cast<double>(MonotonicNs() - gap_from_ns_) * 1e-9;
  if (ctx.log && figures_.restarts > 0) {
    ctx.log->warn("command stream resumed after restart {}: the board went {:.3f} s without commands",
                  figures_.restarts, figures_.command_gap_s);
  }
}

runtime::StepStatus SpinalBridgeComponent::Report(runtime::Time now) {
  const LinkState link = link_.State();
  rate_.Update(now, link.counters);
  if (now.ns - last_status_ns_ >= 100'000'000) {
    last_status_ns_ = now.ns;
    status_->Publish(MakeBoardStatus(now, link, rate_, chain_latency_us_, figures_));
  }
  link_.Flush();
  return runtime::StepStatus::Ok(LinkSummary(link, rate_, baud_(), figures_.attitude_error));
}

}  // namespace delta::spinal_bridge
