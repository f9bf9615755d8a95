// delta_sim: the software-in-the-loop twin. MuJoCo physics at 1 kHz generated from the robot
// description, the emulated Spinal board behind a pty (connect the bridge to the printed path or
// to --link), motion capture published on DDS. Real-time pacing by --speed (1 = real time,
// 0 = as fast as possible); the achieved real-time factor is reported at the end.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <optional>
#include <random>
#include <sstream>
#include <thread>

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include "cli_args.hpp"
#include "delta/components/register_all.hpp"
#include "delta/runtime/bringup.hpp"
#include "delta/runtime/error.hpp"
#include "delta/runtime/host.hpp"
#include "delta/runtime/lockstep.hpp"
#include "delta/runtime/logging.hpp"
#include "delta/runtime/topic.hpp"
#include "delta/spinal_bridge/serial_port.hpp"
#include "emulated_spinal/spinal_emulator.hpp"
#include "twin/hand_over.hpp"
#include "twin/magnet.hpp"
#include "twin/prop_monitor.hpp"
#include "twin/scene.hpp"
#include "twin/sensor_models.hpp"
#include "twin/twin.hpp"

namespace {

using namespace delta;

volatile sig_atomic_t g_stop = 0;
void OnSignal(int) { g_stop = 1; }

// What the command line asks of the twin.
struct SimConfig {
  unsigned seed = 1;
  double speed = 1.0, seconds = 1e9, mocap_dropout_s = 1e18, mocap_rate_hz = 120.0, mocap_latency_s = 0.01;
  std::string link;
  int lockstep = 0;
  int64_t garbage_period_ns = 0;  // line noise: 16 random bytes between frames this often (0: none)
  bool lockstep_all = false, nominal = false;
};

SimConfig ParseConfig(const tools::Args& a) {
  SimConfig c;
  // --seed, else DELTA_SIM_SEED (set by scenario runners through the launcher), else 1.
  const char* env_seed = std::getenv("DELTA_SIM_SEED");
  c.seed = static_cast<unsigned>(a.GetDouble("--seed", env_seed ? std::atof(env_seed) : 1.0));
  c.speed = a.GetDouble("--speed", 1.0);
  // Failure injection for the mocap-loss scenario: the motion-capture stream stops at this time.
  const char* env_dropout = std::getenv("DELTA_SIM_MOCAP_DROPOUT_S");
  c.mocap_dropout_s = a.GetDouble("--mocap-dropout-s", env_dropout ? std::atof(env_dropout) : 1e18);
  c.seconds = a.GetDouble("--seconds", 1e9);
  if (c.speed < 0) throw runtime::ConfigError("--speed must be >= 0 (0 = as fast as possible)");
  c.mocap_rate_hz = a.GetDouble("--mocap-rate", 120.0);
  c.mocap_latency_s = a.GetDouble("--mocap-latency-ms", 10.0) * 1e-3;
  c.link = a.Get("--link");
  // Lockstep: every physics step is a SimClock step acknowledged by `--lockstep N` executors;
  // the serial bytes each side wrote are counted so that each reads exactly those of the
  // previous step (see runtime/include/delta/runtime/lockstep.hpp).
  c.lockstep = static_cast<int>(a.GetDouble("--lockstep", 0));
  const double garbage_hz = a.GetDouble("--inject-garbage-hz", 0.0);
  c.garbage_period_ns = garbage_hz > 0 ? static_cast<int64_t>(1e9 / garbage_hz) : 0;
  // --lockstep-all: every executor processes every step (the reference the targeted protocol
  // must reproduce exactly; slower).
  c.lockstep_all = a.Has("--lockstep-all") || std::getenv("DELTA_LOCKSTEP_ALL") != nullptr;
  // --nominal (or DELTA_SIM_NOMINAL, set by scenario runners) keeps the description's robot.
  c.nominal = a.Has("--nominal") || std::getenv("DELTA_SIM_NOMINAL") != nullptr;
  return c;
}

static_assert(delta_msg_MAX_PROPS == sim::kMaxProps, "the scene holds what delta/sim/props carries");

// --objects FILE (or DELTA_SIM_OBJECTS, set by scenario runners): the YAML scene of props
// (twin/scene.hpp).
std::optional<sim::Scene> SceneFrom(const tools::Args& a) {
  const char* env = std::getenv("DELTA_SIM_OBJECTS");
  const std::string path = a.Get("--objects", env ? env : "");
  if (path.empty()) return std::nullopt;
  return sim::LoadScene(path);
}

sim::MjcfOptions MjcfFrom(const std::optional<sim::Scene>& scene, const sim::Perturbation& p,
                          const model::RobotDescription& desc) {
  sim::MjcfOptions mjcf;
  if (scene) {
    mjcf.extra_worldbody_xml = sim::SceneMjcf(*scene, p.start_xy, p.start_yaw_rad);
    mjcf.extra_equality_xml = sim::SceneEqualityMjcf(*scene, desc.magnet_link);
    // A box is held in a steady squeeze, where MuJoCo's soft friction creeps (measured: the
    // paper's box turned 0.03 rad/s in the grip, far inside its friction cone).
    if (std::any_of(scene->props.begin(), scene->props.end(),
                    [](const auto& p) { return p.kind == sim::PropKind::kBox; }))
      mjcf.noslip_iterations = 10;
  }
  return mjcf;
}

// --disturbance LINK,T,DURATION,FX,FY,FZ,TX,TY,TZ (1-based link, s, N, Nm; repeatable)
void AddDisturbances(const tools::Args& a, const model::RobotDescription& desc, sim::Twin& twin) {
  for (const auto& spec : a.All("--disturbance")) {
    std::vector<double> v;
    std::stringstream ss(spec);
    for (std::string item; std::getline(ss, item, ',');) v.push_back(std::stod(item));
    if (v.size() != 9 || v[0] < 1 || v[0] > desc.link_count()) {
      throw runtime::ConfigError("--disturbance '" + spec +
                                 "': expected LINK,T,DURATION,FX,FY,FZ,TX,TY,TZ with LINK in 1.." +
                                 std::to_string(desc.link_count()));
    }
    twin.AddDisturbance(static_cast<int>(v[0]) - 1, v[1], v[2], Eigen::Vector3d(v[3], v[4], v[5]),
                        Eigen::Vector3d(v[6], v[7], v[8]));
  }
}

// --host-bringup FILE --host-process NAME: that bringup process's components run inside this
// process, stepped on this thread by the lockstep master (no DDS round trip per step; their data
// still goes over DDS, delivered in-process).
std::unique_ptr<runtime::Host> HostedStack(const tools::Args& a) {
  if (!a.Has("--host-process")) return nullptr;
  if (!a.Has("--host-bringup")) throw runtime::ConfigError("--host-process needs --host-bringup FILE");
  const auto bringup = runtime::LoadBringup(a.Get("--host-bringup"));
  if (!bringup.sim_time)
    throw runtime::ConfigError("--host-process: '" + bringup.path + "' is not a simulated-time bringup");
  runtime::HostOptions ho = runtime::HostOptionsFor(bringup, bringup.Process(a.Get("--host-process")));
  ho.external_stepping = true;
  static runtime::ComponentRegistry registry;
  components::RegisterAll(registry);
  return std::make_unique<runtime::Host>(ho, registry, tools::DdsFromArgs(a));
}

// The twin, the emulated board on a pty, motion capture on DDS, and (lockstep) the master.
class SimLoop {
 public:
  SimLoop(const tools::Args& a, const SimConfig& c, const model::RobotDescription& desc)
      : c_(c),
        log_(runtime::MakeLogger("delta_sim")),
        rng_(c.seed),
        perturbation_(c.nominal ? sim::Perturbation::Nominal(desc.link_count())
                                : sim::Perturbation::Draw(c.seed, desc.link_count())),
        scene_(SceneFrom(a)),
        twin_(desc, MjcfFrom(scene_, perturbation_, desc), {}, c.seed),
        imu_(rng_, {}),
        mocap_(rng_, c.mocap_rate_hz, c.mocap_latency_s, 0.001, 0.002),
        board_(desc.link_count()),
        participant_(tools::DdsFromArgs(a), {"delta_sim", ""}),
        mocap_out_(participant_, msg::topic::kMocapPose, msg::QosClass::kStream),
        truth_out_(participant_, msg::topic::kSimTruth, msg::QosClass::kStream),
        props_out_(participant_, msg::topic::kSimProps, msg::QosClass::kStream),
        pty_(spinal_bridge::OpenPty()),
        to_host_("serial:" + c.link + ":to_host"),
        to_board_("serial:" + c.link + ":to_board"),
        next_garbage_ns_(c.garbage_period_ns) {
    // The robot and start of this seed (twin/perturbation.hpp).
    twin_.Apply(perturbation_);
    AddDisturbances(a, desc, twin_);
    if (scene_) {
      props_.emplace(twin_, *scene_, perturbation_.start_yaw_rad);
      hand_over_.emplace(twin_, *scene_);
      magnet_.emplace(twin_, *scene_, desc, perturbation_.start_xy, perturbation_.start_yaw_rad);
      // The twin is the magnet's driver: it listens where the lab's driver would.
      if (magnet_->tool_count() > 0)
        magnet_in_.emplace(participant_, msg::topic::kMagnetCommand, msg::QosClass::kLatched);
      log_->info("scene {}: {} prop(s)", scene_->path, scene_->props.size());
    }
    fcntl(pty_.master, F_SETFL, fcntl(pty_.master, F_GETFL) | O_NONBLOCK);
    if (!c.link.empty()) {
      unlink(c.link.c_str());
      if (symlink(pty_.slave_path.c_str(), c.link.c_str()) != 0)
        throw runtime::ConfigError("--link " + c.link + ": " + std::strerror(errno));
    }
    std::printf("pty: %s\n", pty_.slave_path.c_str());
    std::fflush(stdout);
    stack_ = HostedStack(a);
    if ((c.lockstep > 0 || stack_) && c.link.empty())
      throw runtime::ConfigError("--lockstep needs --link (the serial channel is named after it)");
    if (c.lockstep > 0 || stack_) JoinLockstep();
    log_->info("robot {} ({} links), seed {}, speed {}", desc.name, desc.link_count(), c.seed, c.speed);
    log_->info("seed {}: {}", c.seed, perturbation_.Describe());
  }
  ~SimLoop() {
    if (!c_.link.empty()) unlink(c_.link.c_str());
    close(pty_.master);
  }

  void Run() {
    wall0_ = std::chrono::steady_clock::now();
    while (!g_stop && twin_.time() < c_.seconds) {
      const int64_t now_ns = static_cast<int64_t>(std::llround(twin_.time() * 1e9));
      StepBoard(now_ns, master_ ? ReadLockstepBytes(now_ns) : ReadAvailableBytes(now_ns));
      ApplyBoardOutputs();
      if (magnet_in_) StepMagnet();
      twin_.Step();
      if (hand_over_) {
        for (const auto& name : hand_over_->Step(twin_, twin_.time()))
          log_->info("t={:.3f} s: the hand lets go of '{}' (both end links press on it)", twin_.time(), name);
      }
      if (std::fmod(twin_.time() + 1e-9, 1.0) < 1e-3) {
        const auto th = twin_.Thrusts();
        log_->info("t={:.1f} s base z={:.3f} m thrust=[{:.1f} {:.1f} {:.1f}] N{}", twin_.time(),
                   twin_.BasePosition().z(), th[0], th[1], th[2], board_.outputs().armed ? " armed" : "");
      }
      // Ground truth at 100 Hz for drills and tests; not in lockstep (the parties would have to
      // count it, and lockstep runs check their own records).
      if (!master_ && std::fmod(twin_.time() + 1e-9, 0.01) < 1e-3) PublishTruth(now_ns);
      if (props_ && std::fmod(twin_.time() + 1e-9, 0.01) < 1e-3) PublishProps(now_ns);
      PublishMocap();
      if (master_ && !master_->Step(runtime::Time{static_cast<int64_t>(std::llround(twin_.time() * 1e9))},
                                    std::chrono::milliseconds(5000), [] { return g_stop != 0; })) {
        break;  // stopped while the executors were finishing the step
      }
      if (c_.speed > 0 && !master_) {
        const auto due = wall0_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                      std::chrono::duration<double>(twin_.time() / c_.speed));
        std::this_thread::sleep_until(due);
      }
    }
  }

  void Report() {
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0_).count();
    if (stack_) {
      stack_->RequestStop();
      stack_->Join();
    }
    std::printf("sim_seconds=%.3f wall_seconds=%.3f real_time_factor=%.2f\n", twin_.time(), wall,
                wall > 0 ? twin_.time() / wall : 0.0);
    if (master_) {
      const auto& st = master_->stats();
      std::printf("lockstep_steps=%llu steps_with_work=%llu executor_steps=%llu (%.2f per step)\n",
                  static_cast<unsigned long long>(st.steps), static_cast<unsigned long long>(st.steps_with_work),
                  static_cast<unsigned long long>(st.executor_steps),
                  st.steps ? static_cast<double>(st.executor_steps) / static_cast<double>(st.steps) : 0.0);
    }
  }

 private:
  void JoinLockstep() {
    master_ = std::make_unique<runtime::LockstepMaster>(participant_, static_cast<uint32_t>(c_.lockstep),
                                                        runtime::LockstepOptions{!c_.lockstep_all});
    if (stack_) {
      for (size_t i = 0; i < stack_->executors().size(); ++i)
        master_->AddLocal(*stack_->executors()[i], stack_->sim_clock(i));
      stack_->Start();  // heartbeats and parameters; the executors are stepped here
    }
    if (!master_->WaitForExecutors(std::chrono::seconds(30)))
      throw std::runtime_error("lockstep: executors did not join within 30 s");
    // Every executor has joined the clock, but their data readers may not all have discovered
    // the writers yet (a restarted bridge is discovered afresh); a best-effort sample written
    // before the match is lost and its count never reached. Let discovery settle first.
    std::this_thread::sleep_for(std::chrono::seconds(1));
    log_->info("lockstep with {} executor(s) in other processes and {} in this one", c_.lockstep,
               stack_ ? stack_->executors().size() : 0);
  }

  // Lockstep: exactly what the bridge wrote up to its acks of the previous step; the board's reply.
  std::vector<uint8_t> ReadLockstepBytes(int64_t now_ns) {
    const uint64_t want = master_->Written().Get(to_board_);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
    std::vector<uint8_t> got;
    while (read_from_host_ < want && std::chrono::steady_clock::now() < deadline) {
      const ssize_t n = read(pty_.master, buf_, std::min<uint64_t>(sizeof buf_, want - read_from_host_));
      if (n > 0) {
        got.insert(got.end(), buf_, buf_ + n);
        read_from_host_ += static_cast<uint64_t>(n);
      } else {
        std::this_thread::sleep_for(std::chrono::microseconds(20));
      }
    }
    if (read_from_host_ < want)
      log_->error("lockstep: {} of {} serial bytes from the bridge arrived", read_from_host_, want);
    return board_.OnBytes(got, now_ns);
  }

  // Real time: whatever the bridge wrote; the board's replies.
  std::vector<uint8_t> ReadAvailableBytes(int64_t now_ns) {
    std::vector<uint8_t> to_send;
    for (;;) {
      const ssize_t n = read(pty_.master, buf_, sizeof buf_);
      if (n <= 0) break;
      const auto reply = board_.OnBytes(std::span<const uint8_t>(buf_, static_cast<size_t>(n)), now_ns);
      to_send.insert(to_send.end(), reply.begin(), reply.end());
    }
    return to_send;
  }

  // The board's 1 kHz tick on the twin's sensors; its replies and publications go on the wire.
  void StepBoard(int64_t now_ns, const std::vector<uint8_t>& to_send) {
    sim::BoardSensors s;
    s.acc_mps2 = imu_.Acc(twin_.ImuAccel());
    s.gyro_radps = imu_.Gyro(twin_.ImuGyro());
    s.joint_rad = twin_.JointAngles();
    s.joint_load_frac = twin_.JointLoads();
    s.gimbal_rad = twin_.GimbalAngles();
    s.battery_V = sim::BatteryVoltage(twin_.MotorPower_W());
    auto out_bytes = board_.Step(now_ns, s);
    out_bytes.insert(out_bytes.begin(), to_send.begin(), to_send.end());
    if (c_.garbage_period_ns > 0 && now_ns >= next_garbage_ns_) {
      next_garbage_ns_ += c_.garbage_period_ns;
      for (int k = 0; k < 16; ++k) out_bytes.push_back(static_cast<uint8_t>(rng_() & 0xFF));
    }
    if (master_) master_->CountOwnWrite(to_host_, out_bytes.size());
    if (!out_bytes.empty()) {
      const ssize_t w = write(pty_.master, out_bytes.data(), out_bytes.size());
      (void)w;  // no host on the pty yet: the bytes are dropped, as on a board without a PC
    }
  }

  // The magnet's commands (lockstep: exactly those written up to the previous step, as for the
  // serial bytes), then its rule on this step's poses.
  void StepMagnet() {
    const uint64_t want = master_ ? master_->Written().Get(std::string(msg::topic::kMagnetCommand)) : 0;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
    for (;;) {
      std::vector<runtime::Received<msg::MagnetCommand>> got;
      magnet_taken_ += magnet_in_->Take(got, 16);
      for (const auto& g : got) {
        if (g.value.on != magnet_->on())
          log_->info("t={:.3f} s: magnet {} (request {})", twin_.time(), g.value.on ? "on" : "off", g.value.request_id);
        magnet_->Command(g.value.on);
      }
      if (magnet_taken_ >= want || std::chrono::steady_clock::now() >= deadline) break;
      std::this_thread::sleep_for(std::chrono::microseconds(20));
    }
    if (magnet_taken_ < want) log_->error("lockstep: {} of {} magnet commands arrived", magnet_taken_, want);
    for (const auto& e : magnet_->Step(twin_)) log_->info("t={:.3f} s: {}", twin_.time(), e);
  }

  void ApplyBoardOutputs() {
    const auto& o = board_.outputs();
    twin_.SetThrustCommand(o.armed ? o.thrust_N : std::vector<double>(o.thrust_N.size(), 0.0));
    if (!o.joint_target_rad.empty()) twin_.SetJointTargets(o.joint_target_rad);
    if (!o.gimbal_target_rad.empty()) twin_.SetGimbalTargets(o.gimbal_target_rad);
    if (o.armed != was_armed_) {
      log_->info("board {} at t={:.3f} s", o.armed ? "armed" : "disarmed", twin_.time());
      was_armed_ = o.armed;
    }
  }

  void PublishTruth(int64_t now_ns) {
    const auto& o = board_.outputs();
    msg::SimTruth t{};
    t.header.stamp_ns = t.header.sample_stamp_ns = now_ns;
    t.t_s = twin_.time();
    const Eigen::Vector3d p = twin_.BasePosition(), v = twin_.BaseVelocity();
    for (int k = 0; k < 3; ++k) t.p_WB_m[k] = p[k], t.v_WB_mps[k] = v[k];
    t.floor_contacts = static_cast<uint16_t>(twin_.FloorContacts());
    t.board_armed = o.armed;
    t.board_force_landing = o.force_landing;
    const auto th = twin_.Thrusts();
    t.rotor_count = static_cast<uint8_t>(std::min<size_t>(th.size(), 8));
    for (size_t i = 0; i < t.rotor_count; ++i) t.thrust_N[i] = th[i];
    truth_out_.Write(t);
  }

  // The props at 100 Hz, in lockstep too (counted): the manipulation scenarios measure them.
  void PublishProps(int64_t now_ns) {
    msg::PropState ps{};
    ps.header.stamp_ns = ps.header.sample_stamp_ns = now_ns;
    ps.t_s = twin_.time();
    const auto readings = props_->Read(twin_);
    ps.prop_count = static_cast<uint8_t>(std::min<size_t>(readings.size(), delta_msg_MAX_PROPS));
    for (size_t i = 0; i < ps.prop_count; ++i) {
      const auto& r = readings[i];
      auto& o = ps.props[i];
      std::snprintf(o.name, sizeof o.name, "%s", r.name.c_str());
      std::snprintf(o.kind, sizeof o.kind, "%s", sim::PropKindName(r.kind));
      o.travel_m = r.travel_m;
      o.velocity_mps = r.velocity_mps;
      o.turn_rad = r.turn_rad;
      for (int k = 0; k < 3; ++k) o.p_W_m[k] = r.p_W[k], o.axis_W[k] = r.axis_W[k];
      o.facing_yaw_rad = r.facing_rad;
      o.robot_force_N = r.robot_force_N;
      o.active = r.active;
      o.in_hand = r.in_hand;
      for (int k = 0; k < 3; ++k) o.hand_W_m[k] = r.hand_W[k];
    }
    props_out_.Write(ps);
    if (master_) master_->CountOwnWrite(std::string(msg::topic::kSimProps));
  }

  void PublishMocap() {
    sim::MocapSample m;
    if (!mocap_.Update(twin_.time(), twin_.BasePosition(), Eigen::Quaterniond(twin_.BaseRotation()), m) ||
        twin_.time() >= c_.mocap_dropout_s)
      return;
    msg::MocapPose pose{};
    pose.header.seq = ++seq_;
    pose.header.stamp_ns = static_cast<int64_t>(std::llround(twin_.time() * 1e9));
    pose.header.sample_stamp_ns = static_cast<int64_t>(std::llround(m.t_s * 1e9));
    for (int k = 0; k < 3; ++k) pose.p_WB_m[k] = m.p[k];
    pose.q_WB[0] = m.q.w();
    pose.q_WB[1] = m.q.x();
    pose.q_WB[2] = m.q.y();
    pose.q_WB[3] = m.q.z();
    pose.tracking_valid = true;
    mocap_out_.Write(pose);
    if (master_) master_->CountOwnWrite(std::string(msg::topic::kMocapPose));
  }

  const SimConfig c_;
  std::shared_ptr<spdlog::logger> log_;
  std::mt19937 rng_;
  const sim::Perturbation perturbation_;
  const std::optional<sim::Scene> scene_;
  sim::Twin twin_;
  std::optional<sim::PropMonitor> props_;
  std::optional<sim::HandOver> hand_over_;
  std::optional<sim::Magnet> magnet_;
  sim::ImuModel imu_;
  sim::MocapModel mocap_;
  sim::SpinalEmulator board_;
  runtime::Participant participant_;
  runtime::Writer<msg::MocapPose> mocap_out_;
  runtime::Writer<msg::SimTruth> truth_out_;
  runtime::Writer<msg::PropState> props_out_;
  std::optional<runtime::Reader<msg::MagnetCommand>> magnet_in_;
  uint64_t magnet_taken_ = 0;
  spinal_bridge::PtyPair pty_;
  std::unique_ptr<runtime::Host> stack_;
  std::unique_ptr<runtime::LockstepMaster> master_;
  const std::string to_host_, to_board_;
  uint64_t read_from_host_ = 0;
  int64_t next_garbage_ns_ = 0;
  uint8_t buf_[4096];
  uint32_t seq_ = 0;
  bool was_armed_ = false;
  std::chrono::steady_clock::time_point wall0_;
};

}  // namespace

int main(int argc, char** argv) {
  signal(SIGINT, OnSignal);
  signal(SIGTERM, OnSignal);
  try {
    auto flags = tools::kDdsFlags;
    flags.insert(flags.end(), {"--robot", "--seed", "--link", "--speed", "--seconds", "--mocap-rate",
                               "--mocap-latency-ms", "--objects", "--disturbance", "--lockstep", "--inject-garbage-hz",
                               "--mocap-dropout-s", "--host-bringup", "--host-process"});
    tools::Args a(argc, argv, 1, flags, {"--lockstep-all", "--nominal"});
    runtime::ConfigureLogging(a.Get("--log-level"));
    const std::string robot = a.Get("--robot", std::string(DELTA_SOURCE_DIR_DEFAULT) + "/config/robot_delta.yaml");
    const auto desc = model::LoadRobotDescription(robot);
    const SimConfig config = ParseConfig(a);
    SimLoop loop(a, config, desc);
    loop.Run();
    loop.Report();
    return 0;
  } catch (const runtime::ConfigError& e) {
    std::fprintf(stderr, "delta_sim: configuration error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "delta_sim: %s\n", e.what());
    return 1;
  }
}
