#pragma once
// The supervisor core driven tick by tick on a clock of its own: streams with ages, a board that
// acknowledges as the bridge does, and rigs that start disarmed, armed, or standing.
#include <functional>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "delta/supervision/supervisor.hpp"
#include "robot_fixture.hpp"

namespace delta::supervision {
namespace {

using ::testing::HasSubstr;

constexpr int64_t kTickNs = 10'000'000;
constexpr int64_t kMs = 1'000'000;

// One input as its port holds it: the last sample, when it came, how old it may be.
template <class T>
struct Stream {
  std::optional<T> value;
  int64_t received_ns = 0, max_age_ns = 0;  // 0: no maximum age
  bool updated = false;
  void Send(const T& v, int64_t now_ns) {
    value = v;
    received_ns = now_ns;
    updated = true;
  }
  Latest<T> At(int64_t now_ns) {
    Latest<T> l{value, value && (max_age_ns == 0 || now_ns - received_ns <= max_age_ns), updated};
    updated = false;
    return l;
  }
};

// The bridge and the board behind it, reduced to the arm state the bridge reports: every
// command is acknowledged at once; a stream that stops for 200 ms while armed makes the bridge
// send FORCE_LANDING (the board descends, still armed).
struct BoardDouble {
  bool armed = false, known = true, landing = false;
  int64_t last_command_ns = -1;
  int commands = 0;
  void Take(const std::optional<msg::ActuatorCommand>& c, int64_t now_ns) {
    if (c) {
      ++commands;
      last_command_ns = now_ns;
      if (c->armed != armed || !known) landing = false;
      armed = c->armed || (armed && landing);
      known = true;
    } else if (armed && last_command_ns >= 0 && now_ns - last_command_ns > 200 * kMs) {
      landing = true;
    }
  }
  msg::BoardStatus Status() const {
    msg::BoardStatus s{};
    s.link_up = true;
    s.armed = armed;
    s.arm_state_known = known;
    s.force_landing = landing;
    return s;
  }
};

// The robot lying still on the floor in its standard shape, with every producer alive; a test
// switches producers off or changes the robot's pose.
class SupervisorRig {
 public:
  SupervisorRig() : sup_(SupervisorConfig{}, testing::DeltaRobot()) {
    state_.max_age_ns = 500 * kMs;
    imu_.max_age_ns = 100 * kMs;
    flight_.max_age_ns = ground_.max_age_ns = 100 * kMs;
    battery_.max_age_ns = 1000 * kMs;
    board_status_.max_age_ns = 300 * kMs;
    const auto& d = testing::DeltaRobot();
    robot_.valid = true;
    robot_.health = delta_msg_EST_OK;
    robot_.q_WB[0] = robot_.q_WC[0] = 1.0;
    robot_.joint_count = static_cast<uint8_t>(d.joint_count());
    for (int j = 0; j < d.joint_count(); ++j) robot_.joint_angle_rad[j] = d.standard_joint_angles_rad[j];
    robot_.gimbal_count = static_cast<uint8_t>(d.link_count());
  }

  SupervisorOutput Tick(std::vector<msg::ModeCommand> requests = {}) {
    if (estimator_on) state_.Send(robot_, now_ns);
    imu_.Send(ImuAtRest(), now_ns);
    if (allocators_on) {
      flight_.Send(AllocatorCommand(delta_msg_ALLOC_FLIGHT), now_ns);
      if (ground_allocator_on) ground_.Send(AllocatorCommand(delta_msg_ALLOC_GROUND), now_ns);
    }
    msg::BatteryState b{};
    b.voltage_V = 24.0;
    b.voltage_valid = true;
    battery_.Send(b, now_ns);
    if (bridge_on && now_ns % (100 * kMs) == 0) board_status_.Send(board.Status(), now_ns);
    SupervisorFrame f;
    f.now = core::Time{now_ns};
    f.state = state_.At(now_ns);
    f.imu = imu_.At(now_ns);
    f.flight = flight_.At(now_ns);
    f.ground = ground_.At(now_ns);
    f.trajectory = trajectory_.At(now_ns);
    f.battery = battery_.At(now_ns);
    f.teleop = teleop_.At(now_ns);
    f.manipulation = manipulation_.At(now_ns);
    f.board_status = board_status_.At(now_ns);
    servos_.max_age_ns = 200 * kMs;
    f.servos = servos_.At(now_ns);
    f.requests = std::move(requests);
    SupervisorOutput out = sup_.Step(f);
    board.Take(out.board, now_ns);
    now_ns += kTickNs;
    return out;
  }
  SupervisorOutput Request(delta_msg_ModeCommandKind kind) {
    msg::ModeCommand r{};
    r.kind = kind;
    r.request_id = ++request_id_;
    return Tick({r});
  }
  // Ticks until `done` holds for an output (at most `limit` ticks); the number of ticks taken.
  int TickUntil(const std::function<bool(const SupervisorOutput&)>& done, int limit = 1000) {
    for (int k = 1; k <= limit; ++k) {
      if (done(Tick())) return k;
    }
    return -1;
  }
  // Link plane vertical, as when standing or rolling on the frames.
  void StandOnFrames() {
    robot_.q_WB[0] = robot_.q_WC[0] = std::sqrt(0.5);
    robot_.q_WB[1] = robot_.q_WC[1] = std::sqrt(0.5);
  }
  Supervisor& sup() { return sup_; }
  msg::RobotState& robot() { return robot_; }
  void SendManipulation(const msg::ManipulationSetpoint& m) { manipulation_.Send(m, now_ns); }
  // The joint servos at `q`, each loaded to `load` of its stall torque.
  void SendJointServos(const std::vector<double>& q, double load) {
    msg::ServoStates s{};
    for (size_t j = 0; j < q.size(); ++j) {
      auto& sv = s.servos[s.count++];
      sv.index = static_cast<uint8_t>(2 * j + 1);
      sv.kind = delta_msg_SERVO_JOINT;
      sv.link = static_cast<uint8_t>(j);
      sv.angle_rad = q[j];
      sv.load_frac = load;
    }
    servos_.Send(s, now_ns);
  }
  void SendTeleop(bool deadman, double forward, double yaw) {
    msg::TeleopCommand c{};
    c.deadman = deadman;
    c.linear[0] = forward;
    c.angular[2] = yaw;
    teleop_.Send(c, now_ns);
  }

  BoardDouble board;
  int64_t now_ns = 0;
  bool estimator_on = true, allocators_on = true, ground_allocator_on = true, bridge_on = true;

 private:
  static msg::ImuSample ImuAtRest() {
    msg::ImuSample m{};
    m.acc_mps2[2] = 9.80665;
    m.acc_valid = m.gyro_valid = true;
    return m;
  }
  msg::ActuatorCommand AllocatorCommand(delta_msg_AllocatorId who) const {
    msg::ActuatorCommand c{};
    c.allocator = who;
    c.stage = delta_msg_STAGE_FAST;
    c.solver_ok = true;
    c.rotor_count = 3;
    for (int i = 0; i < 3; ++i) c.thrust_N[i] = 10.0;
    c.header.sample_stamp_ns = now_ns;
    return c;
  }

  Supervisor sup_;
  msg::RobotState robot_{};
  Stream<msg::RobotState> state_;
  Stream<msg::ImuSample> imu_;
  Stream<msg::ActuatorCommand> flight_, ground_;
  Stream<msg::PoseSetpoint> trajectory_;
  Stream<msg::BatteryState> battery_;
  Stream<msg::TeleopCommand> teleop_;
  Stream<msg::ManipulationSetpoint> manipulation_;
  Stream<msg::BoardStatus> board_status_;
  Stream<msg::ServoStates> servos_;
  uint32_t request_id_ = 0;
};

class ArmedRig : public SupervisorRig {
 public:
  ArmedRig() {
    Request(delta_msg_CMD_ARM);
    TickUntil([](const SupervisorOutput& o) { return o.mode.flight_state == delta_msg_FS_ARM_ON; });
  }
};

class StandingRig : public ArmedRig {
 public:
  explicit StandingRig(int link) {
    StandOnFrames();
    robot().contact_valid = true;
    robot().contact_link = static_cast<uint8_t>(link);
    Request(delta_msg_CMD_STAND);
    TickUntil([](const SupervisorOutput&) { return false; }, 510);  // the 5 s stand-up and some
  }
  msg::ManipulationSetpoint Ground(double pitch, double q1, double q2) const {
    msg::ManipulationSetpoint m{};
    m.domain = delta_msg_MD_GROUND;
    m.joint_count = 2;
    m.joint_target_rad[0] = q1;
    m.joint_target_rad[1] = q2;
    m.baselink_pitch_rad = pitch;
    return m;
  }
};

inline msg::ModeCommand RequestWith(delta_msg_ModeCommandKind kind, std::vector<double> args, uint32_t id = 0) {
  msg::ModeCommand r{};
  r.kind = kind;
  r.request_id = id;
  r.arg_count = static_cast<uint8_t>(args.size());
  std::copy(args.begin(), args.end(), r.args);
  return r;
}

inline msg::ModeCommand GraspRequest(std::vector<double> args) {
  return RequestWith(delta_msg_CMD_GRASP, std::move(args));
}

inline msg::ModeCommand JointsRequest(double q) {
  msg::ModeCommand r{};
  r.kind = delta_msg_CMD_JOINTS;
  r.arg_count = 2;
  r.args[0] = r.args[1] = q;
  return r;
}

inline std::vector<double> BoardJoints(const BoardDouble&, const SupervisorOutput& out) {
  return std::vector<double>(out.board->joint_target_rad, out.board->joint_target_rad + out.board->joint_count);
}

// On the ground before standing: a grasp by width closes the end links (joint targets folded
// past the standard shape), is held once the joint servos stay loaded, keeps the joints from
// other commands, is not released in the air, and releasing on the ground opens the links.

}  // namespace
}  // namespace delta::supervision
