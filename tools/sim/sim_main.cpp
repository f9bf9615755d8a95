// delta_sim: the software-in-the-loop twin. MuJoCo physics at 1 kHz generated from the robot
// description, the emulated Spinal board behind a pty (connect the bridge to the printed path or
// to --link), motion capture published on DDS. Real-time pacing by --speed (1 = real time,
// 0 = as fast as possible); the achieved real-time factor is reported at the end.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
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
#include "twin/sensor_models.hpp"
#include "twin/twin.hpp"

namespace {
volatile sig_atomic_t g_stop = 0;
void OnSignal(int) { g_stop = 1; }
}  // namespace

int main(int argc, char** argv) {
  using namespace delta;
  signal(SIGINT, OnSignal);
  signal(SIGTERM, OnSignal);
  try {
    auto flags = tools::kDdsFlags;
    flags.insert(flags.end(), {"--robot", "--seed", "--link", "--speed", "--seconds", "--mocap-rate",
                               "--mocap-latency-ms", "--objects", "--disturbance", "--lockstep", "--inject-garbage-hz",
                               "--mocap-dropout-s", "--host-bringup", "--host-process"});
    tools::Args a(argc, argv, 1, flags, {"--lockstep-all", "--nominal"});
    runtime::ConfigureLogging(a.Get("--log-level"));
    auto log = runtime::MakeLogger("delta_sim");
    const std::string robot = a.Get("--robot", std::string(DELTA_SOURCE_DIR_DEFAULT) + "/config/robot_delta.yaml");
    const auto desc = model::LoadRobotDescription(robot);
    // --seed, else DELTA_SIM_SEED (set by scenario runners through the launcher), else 1.
    const char* env_seed = std::getenv("DELTA_SIM_SEED");
    const unsigned seed = static_cast<unsigned>(a.GetDouble("--seed", env_seed ? std::atof(env_seed) : 1.0));
    const double speed = a.GetDouble("--speed", 1.0);
    // Failure injection for the mocap-loss scenario: the motion-capture stream stops at this time.
    const char* env_dropout = std::getenv("DELTA_SIM_MOCAP_DROPOUT_S");
    const double mocap_dropout_s = a.GetDouble("--mocap-dropout-s", env_dropout ? std::atof(env_dropout) : 1e18);
    const double seconds = a.GetDouble("--seconds", 1e9);
    if (speed < 0) throw runtime::ConfigError("--speed must be >= 0 (0 = as fast as possible)");
    std::mt19937 rng(seed);
    sim::MjcfOptions mjcf;
    if (a.Has("--objects")) {
      std::ifstream f(a.Get("--objects"));
      if (!f) throw runtime::ConfigError("--objects: cannot read '" + a.Get("--objects") + "'");
      mjcf.extra_worldbody_xml.assign(std::istreambuf_iterator<char>(f), {});
    }
    sim::Twin twin(desc, mjcf, {}, seed);
    // The robot and start of this seed (twin/perturbation.hpp); --nominal (or DELTA_SIM_NOMINAL,
    // set by scenario runners) keeps the description's.
    const sim::Perturbation perturbation = a.Has("--nominal") || std::getenv("DELTA_SIM_NOMINAL") != nullptr
                                               ? sim::Perturbation::Nominal(desc.link_count())
                                               : sim::Perturbation::Draw(seed, desc.link_count());
    twin.Apply(perturbation);
    // --disturbance LINK,T,DURATION,FX,FY,FZ,TX,TY,TZ (1-based link, s, N, Nm; repeatable)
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
    sim::ImuModel imu(rng, {});
    sim::MocapModel mocap(rng, a.GetDouble("--mocap-rate", 120.0), a.GetDouble("--mocap-latency-ms", 10.0) * 1e-3,
                          0.001, 0.002);
    sim::SpinalEmulator board(desc.link_count());
    runtime::Participant participant(tools::DdsFromArgs(a), {"delta_sim", ""});
    runtime::Writer<msg::MocapPose> mocap_out(participant, msg::topic::kMocapPose, msg::QosClass::kStream);
    runtime::Writer<msg::SimTruth> truth_out(participant, msg::topic::kSimTruth, msg::QosClass::kStream);
    const auto pty = spinal_bridge::OpenPty();
    fcntl(pty.master, F_SETFL, fcntl(pty.master, F_GETFL) | O_NONBLOCK);
    const std::string link = a.Get("--link");
    if (!link.empty()) {
      unlink(link.c_str());
      if (symlink(pty.slave_path.c_str(), link.c_str()) != 0)
        throw runtime::ConfigError("--link " + link + ": " + std::strerror(errno));
    }
    std::printf("pty: %s\n", pty.slave_path.c_str());
    std::fflush(stdout);
    // Lockstep: every physics step is a SimClock step acknowledged by `--lockstep N` executors;
    // the serial bytes each side wrote are counted so that each reads exactly those of the
    // previous step (see runtime/include/delta/runtime/lockstep.hpp).
    const int lockstep = static_cast<int>(a.GetDouble("--lockstep", 0));
    // Line noise for robustness tests: 16 random bytes between frames, this often (simulated time).
    const double garbage_hz = a.GetDouble("--inject-garbage-hz", 0.0);
    const int64_t garbage_period_ns = garbage_hz > 0 ? static_cast<int64_t>(1e9 / garbage_hz) : 0;
    int64_t next_garbage_ns = garbage_period_ns;
    // --host-bringup FILE --host-process NAME: that bringup process's components run inside this
    // process, stepped on this thread by the lockstep master (no DDS round trip per step; their
    // data still goes over DDS, delivered in-process).
    std::unique_ptr<runtime::Host> stack;
    if (a.Has("--host-process")) {
      if (!a.Has("--host-bringup")) throw runtime::ConfigError("--host-process needs --host-bringup FILE");
      const auto bringup = runtime::LoadBringup(a.Get("--host-bringup"));
      if (!bringup.sim_time)
        throw runtime::ConfigError("--host-process: '" + bringup.path + "' is not a simulated-time bringup");
      runtime::HostOptions ho = runtime::HostOptionsFor(bringup, bringup.Process(a.Get("--host-process")));
      ho.external_stepping = true;
      static runtime::ComponentRegistry registry;
      components::RegisterAll(registry);
      stack = std::make_unique<runtime::Host>(ho, registry, tools::DdsFromArgs(a));
    }
    if ((lockstep > 0 || stack) && link.empty())
      throw runtime::ConfigError("--lockstep needs --link (the serial channel is named after it)");
    std::unique_ptr<runtime::LockstepMaster> master;
    const std::string to_host = "serial:" + link + ":to_host", to_board = "serial:" + link + ":to_board";
    uint64_t read_from_host = 0;
    if (lockstep > 0 || stack) {
      // --lockstep-all: every executor processes every step (the reference the targeted
      // protocol must reproduce exactly; slower).
      const bool all = a.Has("--lockstep-all") || std::getenv("DELTA_LOCKSTEP_ALL") != nullptr;
      master = std::make_unique<runtime::LockstepMaster>(participant, static_cast<uint32_t>(lockstep),
                                                         runtime::LockstepOptions{!all});
      if (stack) {
        for (size_t i = 0; i < stack->executors().size(); ++i)
          master->AddLocal(*stack->executors()[i], stack->sim_clock(i));
        stack->Start();  // heartbeats and parameters; the executors are stepped here
      }
      if (!master->WaitForExecutors(std::chrono::seconds(30)))
        throw std::runtime_error("lockstep: executors did not join within 30 s");
      // Every executor has joined the clock, but their data readers may not all have discovered
      // the writers yet (a restarted bridge is discovered afresh); a best-effort sample written
      // before the match is lost and its count never reached. Let discovery settle first.
      std::this_thread::sleep_for(std::chrono::seconds(1));
      log->info("lockstep with {} executor(s) in other processes and {} in this one", lockstep,
                stack ? stack->executors().size() : 0);
    }
    log->info("robot {} ({} links), seed {}, speed {}", desc.name, desc.link_count(), seed, speed);
    log->info("seed {}: {}", seed, perturbation.Describe());
    uint8_t buf[4096];
    uint32_t seq = 0;
    bool was_armed = false;
    const auto wall0 = std::chrono::steady_clock::now();
    while (!g_stop && twin.time() < seconds) {
      const int64_t now_ns = static_cast<int64_t>(std::llround(twin.time() * 1e9));
      std::vector<uint8_t> to_send;
      if (master) {
        // Exactly what the bridge wrote up to its acks of the previous step.
        const uint64_t want = master->Written().Get(to_board);
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
        std::vector<uint8_t> got;
        while (read_from_host < want && std::chrono::steady_clock::now() < deadline) {
          const ssize_t n = read(pty.master, buf, std::min<uint64_t>(sizeof buf, want - read_from_host));
          if (n > 0) {
            got.insert(got.end(), buf, buf + n);
            read_from_host += static_cast<uint64_t>(n);
          } else {
            std::this_thread::sleep_for(std::chrono::microseconds(20));
          }
        }
        if (read_from_host < want)
          log->error("lockstep: {} of {} serial bytes from the bridge arrived", read_from_host, want);
        to_send = board.OnBytes(got, now_ns);
      } else {
        for (;;) {
          const ssize_t n = read(pty.master, buf, sizeof buf);
          if (n <= 0) break;
          const auto reply = board.OnBytes(std::span<const uint8_t>(buf, static_cast<size_t>(n)), now_ns);
          to_send.insert(to_send.end(), reply.begin(), reply.end());
        }
      }
      sim::BoardSensors s;
      s.acc_mps2 = imu.Acc(twin.ImuAccel());
      s.gyro_radps = imu.Gyro(twin.ImuGyro());
      s.joint_rad = twin.JointAngles();
      s.gimbal_rad = twin.GimbalAngles();
      s.battery_V = sim::BatteryVoltage(twin.MotorPower_W());
      auto out_bytes = board.Step(now_ns, s);
      out_bytes.insert(out_bytes.begin(), to_send.begin(), to_send.end());
      if (garbage_period_ns > 0 && now_ns >= next_garbage_ns) {
        next_garbage_ns += garbage_period_ns;
        for (int k = 0; k < 16; ++k) out_bytes.push_back(static_cast<uint8_t>(rng() & 0xFF));
      }
      if (master) master->CountOwnWrite(to_host, out_bytes.size());
      if (!out_bytes.empty()) {
        const ssize_t w = write(pty.master, out_bytes.data(), out_bytes.size());
        (void)w;  // no host on the pty yet: the bytes are dropped, as on a board without a PC
      }
      const auto& o = board.outputs();
      twin.SetThrustCommand(o.armed ? o.thrust_N : std::vector<double>(o.thrust_N.size(), 0.0));
      if (!o.joint_target_rad.empty()) twin.SetJointTargets(o.joint_target_rad);
      if (!o.gimbal_target_rad.empty()) twin.SetGimbalTargets(o.gimbal_target_rad);
      if (o.armed != was_armed) {
        log->info("board {} at t={:.3f} s", o.armed ? "armed" : "disarmed", twin.time());
        was_armed = o.armed;
      }
      twin.Step();
      if (std::fmod(twin.time() + 1e-9, 1.0) < 1e-3) {
        const auto th = twin.Thrusts();
        log->info("t={:.1f} s base z={:.3f} m thrust=[{:.1f} {:.1f} {:.1f}] N{}", twin.time(), twin.BasePosition().z(),
                  th[0], th[1], th[2], o.armed ? " armed" : "");
      }
      // Ground truth at 100 Hz for drills and tests; not in lockstep (the parties would have to
      // count it, and lockstep runs check their own records).
      if (!master && std::fmod(twin.time() + 1e-9, 0.01) < 1e-3) {
        msg::SimTruth t{};
        t.header.stamp_ns = t.header.sample_stamp_ns = now_ns;
        t.t_s = twin.time();
        const Eigen::Vector3d p = twin.BasePosition(), v = twin.BaseVelocity();
        for (int k = 0; k < 3; ++k) t.p_WB_m[k] = p[k], t.v_WB_mps[k] = v[k];
        t.floor_contacts = static_cast<uint16_t>(twin.FloorContacts());
        t.board_armed = o.armed;
        t.board_force_landing = o.force_landing;
        const auto th = twin.Thrusts();
        t.rotor_count = static_cast<uint8_t>(std::min<size_t>(th.size(), 8));
        for (size_t i = 0; i < t.rotor_count; ++i) t.thrust_N[i] = th[i];
        truth_out.Write(t);
      }
      sim::MocapSample m;
      if (mocap.Update(twin.time(), twin.BasePosition(), Eigen::Quaterniond(twin.BaseRotation()), m) &&
          twin.time() < mocap_dropout_s) {
        msg::MocapPose pose{};
        pose.header.seq = ++seq;
        pose.header.stamp_ns = static_cast<int64_t>(std::llround(twin.time() * 1e9));
        pose.header.sample_stamp_ns = static_cast<int64_t>(std::llround(m.t_s * 1e9));
        for (int k = 0; k < 3; ++k) pose.p_WB_m[k] = m.p[k];
        pose.q_WB[0] = m.q.w();
        pose.q_WB[1] = m.q.x();
        pose.q_WB[2] = m.q.y();
        pose.q_WB[3] = m.q.z();
        pose.tracking_valid = true;
        mocap_out.Write(pose);
        if (master) master->CountOwnWrite(std::string(msg::topic::kMocapPose));
      }
      if (master && !master->Step(runtime::Time{static_cast<int64_t>(std::llround(twin.time() * 1e9))},
                                  std::chrono::milliseconds(5000), [] { return g_stop != 0; })) {
        break;  // stopped while the executors were finishing the step
      }
      if (speed > 0 && !master) {
        const auto due = wall0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                     std::chrono::duration<double>(twin.time() / speed));
        std::this_thread::sleep_until(due);
      }
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    if (stack) {
      stack->RequestStop();
      stack->Join();
    }
    std::printf("sim_seconds=%.3f wall_seconds=%.3f real_time_factor=%.2f\n", twin.time(), wall,
                wall > 0 ? twin.time() / wall : 0.0);
    if (master) {
      const auto& st = master->stats();
      std::printf("lockstep_steps=%llu steps_with_work=%llu executor_steps=%llu (%.2f per step)\n",
                  static_cast<unsigned long long>(st.steps), static_cast<unsigned long long>(st.steps_with_work),
                  static_cast<unsigned long long>(st.executor_steps),
                  st.steps ? static_cast<double>(st.executor_steps) / static_cast<double>(st.steps) : 0.0);
    }
    if (!link.empty()) unlink(link.c_str());
    close(pty.master);
    return 0;
  } catch (const runtime::ConfigError& e) {
    std::fprintf(stderr, "delta_sim: configuration error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "delta_sim: %s\n", e.what());
    return 1;
  }
}
