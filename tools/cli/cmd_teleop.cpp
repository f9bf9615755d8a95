// delta teleop [--device PATH | --name NAME] [--layout NAME|auto] [--rate HZ] [--keyboard] [--duration S]
//              [--grasp-width M [--grasp-mass KG]]:
// the joystick teleoperation client of the host PC. It reads the pad (Linux joystick API,
// non-blocking), publishes TeleopCommand at a fixed rate with the dead-man state, sends the
// pad's chords as supervisor requests (the same path as `delta cmd`) and shows on one status
// line the pad, the mode and the answer to the last request. An unplugged pad releases the
// dead-man at once and is waited for; --keyboard drives the same from a terminal. The grasp chord
// closes on the object the client was started for (--grasp-width, --grasp-mass).
#include <chrono>
#include <cstdio>
#include <optional>
#include <thread>
#include <vector>

#include <termios.h>
#include <unistd.h>

#include "cli_args.hpp"
#include "commands.hpp"
#include "delta/runtime/error.hpp"
#include "delta/runtime/host.hpp"
#include "delta/runtime/logging.hpp"
#include "delta/runtime/topic.hpp"
#include "joystick_device.hpp"
#include "scenario/mode_request.hpp"
#include "teleop_mapper.hpp"
#include "tool_paths.hpp"

namespace delta::tools {

namespace {

using teleop::PadRequest;
using teleop::TeleopFrame;

// The DDS side: teleop stream out, requests out, the supervisor's answers in.
// The object the grasp chord closes on: its width (none: the chord is refused here) and mass.
struct GraspObject {
  std::optional<double> width_m;
  double mass_kg = 0.0;
};

class TeleopLink {
 public:
  TeleopLink(const runtime::DdsConfig& dds, GraspObject grasp)
      : grasp_(grasp),
        p_(dds, {"delta-teleop", ""}),
        teleop_(p_, msg::topic::kTeleop, msg::QosClass::kCommand),
        requests_(p_, msg::topic::kModeCommand, msg::QosClass::kRequest),
        mode_(p_, msg::topic::kModeState, msg::QosClass::kLatched),
        next_id_(static_cast<uint32_t>(getpid()) * 1000u) {}

  void Publish(const TeleopFrame& f, uint32_t buttons, int64_t stamp_ns) {
    teleop_.Write(MakeTeleopCommand(f, buttons, stamp_ns));
    for (PadRequest r : f.requests) Send(r);
  }
  void Send(PadRequest r) {
    std::vector<double> values;
    if (r == PadRequest::kGrasp) {
      if (!grasp_.width_m) {
        answer_ = "grasp: not sent: start the client with --grasp-width (the object's width, m)";
        return;
      }
      values = {delta_msg_GRASP_BY_WIDTH, *grasp_.width_m, grasp_.mass_kg};
    }
    pending_id_ = ++next_id_;
    pending_ = teleop::RequestName(r);
    requests_.Write(MakeModeCommand(ModeCommandKindOf(pending_), values, "teleop", pending_id_));
    answer_ = pending_ + ": sent";
  }
  // The mode and the answer to the last request; the robot lost when its mode state (at least
  // every 30 ms from the supervisor) has not come for a second.
  std::string Status() {
    const auto now = std::chrono::steady_clock::now();
    while (mode_.TakeLatest(state_)) have_state_ = true, last_state_ = now;
    if (have_state_ && now - last_state_ > std::chrono::seconds(1)) {
      char b[96];
      std::snprintf(b, sizeof b, "robot lost: no mode state for %.1f s | ",
                    std::chrono::duration<double>(now - last_state_).count());
      return b + answer_;
    }
    if (have_state_ && pending_id_ != 0 && state_.last_request_id == pending_id_) {
      answer_ = pending_ +
                (state_.last_request_accepted ? ": accepted" : ": refused: " + std::string(state_.last_request_error));
      pending_id_ = 0;
    }
    if (!have_state_) return "no mode supervisor yet | " + answer_;
    return std::string(msg::EnumName(state_.flight_state)) + " " + std::string(msg::EnumName(state_.ground_mode)) +
           " " + std::string(msg::EnumName(state_.motion_mode)) + " | " + answer_;
  }

 private:
  GraspObject grasp_;
  runtime::Participant p_;
  runtime::Writer<msg::TeleopCommand> teleop_;
  runtime::Writer<msg::ModeCommand> requests_;
  runtime::Reader<msg::ModeState> mode_;
  uint32_t next_id_, pending_id_ = 0;
  std::string pending_, answer_ = "no request yet";
  msg::ModeState state_{};
  bool have_state_ = false;
  std::chrono::steady_clock::time_point last_state_;
};

// The pad: device, layout, state; reopened when it comes back.
class PadSource {
 public:
  PadSource(std::string path, std::string layout, std::vector<teleop::PadLayout> layouts)
      : path_(std::move(path)), requested_(std::move(layout)), layouts_(std::move(layouts)) {}
  TeleopFrame Tick(double now_s) {
    if (!dev_.is_open() && now_s >= retry_at_) Reopen(now_s);
    events_.clear();
    if (dev_.is_open() && dev_.Read(events_) == teleop::JoystickDevice::ReadStatus::kUnplugged) {
      pad_.ReleaseAll();  // at once: the dead-man is released in this very tick
      mapper_.Reset();
      layout_ = nullptr;
      describe_ = "pad " + path_ + " unplugged: dead-man released, waiting for it";
      retry_at_ = now_s + 0.5;
    }
    for (const js_event& e : events_) pad_.Apply(e);
    if (dev_.is_open() && !layout_) ChooseLayout();
    return layout_ ? mapper_.Map(pad_, *layout_, now_s) : TeleopFrame{};
  }
  uint32_t buttons() const { return pad_.ButtonMask(); }
  const std::string& describe() const { return describe_; }

 private:
  void Reopen(double now_s) {
    retry_at_ = now_s + 0.5;
    if (const std::string err = dev_.Open(path_); !err.empty()) {
      describe_ = "pad: " + err + "; retrying";
      return;
    }
    pad_ = teleop::PadState{};
    describe_ = "pad " + path_ + " open";
  }
  void ChooseLayout() {
    // A joydev device says its counts; a plain file (a recorded stream) has said them in its
    // INIT burst by the time any control moves.
    const int axes = dev_.axes() >= 0 ? dev_.axes() : pad_.axes_seen();
    const int buttons = dev_.buttons() >= 0 ? dev_.buttons() : pad_.buttons_seen();
    if (requested_ == "auto" && (axes == 0 || buttons == 0)) return;
    layout_ = &teleop::ChooseLayout(layouts_, requested_, dev_.name(), axes, buttons);
    describe_ = "pad " + path_ + " (" + (dev_.name().empty() ? "no name" : dev_.name()) + ") layout " + layout_->name;
  }
  std::string path_, requested_;
  std::vector<teleop::PadLayout> layouts_;
  teleop::JoystickDevice dev_;
  teleop::PadState pad_;
  teleop::TeleopMapper mapper_;
  const teleop::PadLayout* layout_ = nullptr;
  std::vector<js_event> events_;
  double retry_at_ = 0.0;
  std::string describe_ = "pad: not open yet";
};

// A terminal without a pad: w/s a/d r/f q/e move (held by the terminal's key repeat), 1 arm,
// t take-off, l land, k force-land, h halt, u stand, j down, y fly, m manipulation, n locomotion,
// g grasp, v release.
class KeyboardSource {
 public:
  KeyboardSource() {
    if (tcgetattr(STDIN_FILENO, &saved_) == 0) {
      termios raw = saved_;
      raw.c_lflag &= static_cast<tcflag_t>(~(ICANON | ECHO));
      raw.c_cc[VMIN] = 0;
      raw.c_cc[VTIME] = 0;
      restore_ = tcsetattr(STDIN_FILENO, TCSANOW, &raw) == 0;
    }
  }
  ~KeyboardSource() {
    if (restore_) tcsetattr(STDIN_FILENO, TCSANOW, &saved_);
  }
  TeleopFrame Tick(double now_s) {
    TeleopFrame f;
    char c = 0;
    while (read(STDIN_FILENO, &c, 1) == 1) Key(c, now_s, f);
    if (now_s - last_motion_s_ < 0.3) {
      f.deadman = true;
      f.linear = linear_;
      f.yaw = yaw_;
    }
    return f;
  }

 private:
  void Key(char c, double now_s, TeleopFrame& f) {
    static const std::string kMoves = "wsadrfqe";
    if (const auto i = kMoves.find(c); i != std::string::npos) {
      const double sign = i % 2 == 0 ? 1.0 : -1.0;
      linear_.setZero();
      yaw_ = 0.0;
      if (i < 6)
        linear_[static_cast<Eigen::Index>(i / 2)] = sign;
      else
        yaw_ = sign;
      last_motion_s_ = now_s;
      return;
    }
    static const std::vector<std::pair<char, PadRequest>> kKeys = {
        {'1', PadRequest::kArm},        {'t', PadRequest::kTakeoff}, {'l', PadRequest::kLand},
        {'k', PadRequest::kForceLand},  {'h', PadRequest::kHalt},    {'u', PadRequest::kStand},
        {'j', PadRequest::kDown},       {'y', PadRequest::kFly},     {'m', PadRequest::kManipulation},
        {'n', PadRequest::kLocomotion}, {'g', PadRequest::kGrasp},   {'v', PadRequest::kRelease}};
    for (const auto& [key, r] : kKeys)
      if (c == key) f.requests.push_back(r);
  }
  termios saved_{};
  bool restore_ = false;
  Eigen::Vector3d linear_ = Eigen::Vector3d::Zero();
  double yaw_ = 0.0, last_motion_s_ = -1.0;
};

}  // namespace

int CmdTeleop(int argc, char** argv) {
  auto flags = kDdsFlags;
  flags.insert(flags.end(),
               {"--device", "--name", "--layout", "--rate", "--duration", "--grasp-width", "--grasp-mass"});
  Args a(argc, argv, 2, flags, {"--keyboard"});
  runtime::ConfigureLogging(a.Get("--log-level", "warn"));
  const double rate = a.GetDouble("--rate", 50.0);
  if (!(rate >= 1.0 && rate <= 500.0)) throw runtime::ConfigError("--rate must be 1..500 Hz");
  const double duration = a.GetDouble("--duration", 0.0);
  std::string path = a.Get("--device", "/dev/input/js0");
  if (a.Has("--name")) {
    const auto found = teleop::JoystickDevice::FindByName(a.Get("--name"));
    if (!found) throw runtime::ConfigError("no /dev/input/js* named like '" + a.Get("--name") + "'");
    path = *found;
  }
  GraspObject grasp;
  if (a.Has("--grasp-width")) {
    grasp.width_m = a.GetDouble("--grasp-width", 0.0);
    if (!(*grasp.width_m > 0.0)) throw runtime::ConfigError("--grasp-width must be a width > 0 m");
  }
  grasp.mass_kg = a.GetDouble("--grasp-mass", 0.0);
  if (!(grasp.mass_kg >= 0.0)) throw runtime::ConfigError("--grasp-mass must be >= 0 kg");
  if (a.Has("--grasp-mass") && !grasp.width_m) throw runtime::ConfigError("--grasp-mass needs --grasp-width");
  TeleopLink link(DdsFromArgs(a), grasp);
  std::optional<PadSource> pad;
  std::optional<KeyboardSource> keys;
  if (a.Has("--keyboard"))
    keys.emplace();
  else
    pad.emplace(path, a.Get("--layout", "auto"), teleop::LoadPadLayouts(SourceDir() + "/config/joystick"));
  const bool tty = isatty(STDOUT_FILENO) != 0;
  const auto period = std::chrono::duration<double>(1.0 / rate);
  const auto t0 = std::chrono::steady_clock::now();
  std::string last_line;
  for (auto next = t0;; next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period)) {
    std::this_thread::sleep_until(next);
    const double now_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if ((duration > 0 && now_s > duration) || runtime::StopSignalPending()) break;
    const TeleopFrame f = keys ? keys->Tick(now_s) : pad->Tick(now_s);
    link.Publish(f, pad ? pad->buttons() : 0u,
                 std::chrono::duration_cast<std::chrono::nanoseconds>(next.time_since_epoch()).count());
    const std::string line = (keys ? std::string("keyboard") : pad->describe()) + " | " +
                             (f.deadman ? "dead-man held" : "dead-man released") + " | " + link.Status();
    if (line != last_line) std::printf(tty ? "\r\033[K%s" : "%s\n", line.c_str()), std::fflush(stdout);
    last_line = line;
  }
  // The operator let go: the dead-man released at once, not after the supervisor's teleop timeout.
  link.Publish(TeleopFrame{}, 0u,
               std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
                   .count());
  if (tty) std::printf("\n");
  return 0;
}

}  // namespace delta::tools
