#include "scenario/demo_flight_section.hpp"

#include <cstdio>

#include "scenario/demo_recording.hpp"
#include "scenario/demo_tables.hpp"
#include "scenario/scenario_result.hpp"

namespace delta::tools {

using report::N;
using report::Row;
using report::Table;
using report::V;

bool WriteFlightSection(std::ostream& r, const runtime::DdsConfig& dds, const std::string& out, unsigned seed,
                        double* circle_energy_per_m_J) {
  r << "\n## Flight experiments in the SIL twin\n\n"
    << "Each mission is `delta scenario run <name>`: the flight stack launched as five processes (simulator with the "
    << "emulated Spinal board behind a pty, bridge, estimator, flight allocator, supervisor) on its own DDS domain, "
       "driven "
    << "through `delta/mode/command` and `delta/trajectory` exactly as `delta cmd` and a user's script would. Errors "
       "are the "
    << "estimator's CoG state against the reference; power is the momentum-theory rotor model of the twin applied to "
       "the "
    << "commanded thrusts (the paper estimated it on the real motors from thrust, voltage and PWM). Hover runs in real "
       "time, "
    << "so that its control-chain latency is a real one; the others run in lockstep simulated time, so that their "
       "numbers "
    << "are reproducible: the same seed gives the same metrics (`delta scenario run NAME --lockstep --seed N`). Here "
       "they "
    << "run with the stack inside the simulator's process (`--container`, `bringup/sim_container.yaml`), which gives "
       "the "
    << "same metrics as the five processes of `bringup/sim.yaml` (test `LockstepScenario`) at about four times the "
       "speed. "
    << "In lockstep each hop of the control chain takes one 1 ms simulation step by construction, so its chain latency "
       "is 4 ms; "
    << "the real-time figure is the one to compare with hardware.\n\n";
  bool all = true;
  auto run = [&](const std::string& name, bool lockstep, bool record = false) {
    ScenarioOptions o{seed, lockstep, lockstep, "", false, true};
    o.record = record;
    ScenarioResult res = RunScenario(name, dds, out + "/" + name, o);
    all = all && res.passed;
    r << "### " << name
      << (lockstep ? " (lockstep, `bringup/sim_container.yaml`)" : " (real time, `bringup/sil_flight.yaml`)")
      << (res.passed ? "" : " — **FAILED: " + res.failure + "**") << "\n\n";
    return res;
  };
  {
    const auto h = run("hover", false);
    const auto& m = h.metrics;
    Table(r, {{"landed", m.Raw("landed"), "-"},
              {"position RMS x, y, z [m]", V(m.Vector("pos_rms_m")), "- (hover not reported)"},
              {"attitude RMS roll, pitch, yaw [rad]", V(m.Vector("att_rms_rad")), "-"},
              {"max thrust [N]", N(m.Number("max_thrust_N")), "-"},
              {"mean power [W]", N(m.Number("mean_power_W")), "-"}});
    report::Timing(r, m);
    r << "![hover](hover/hover.png)\n\n";
  }
  {
    const auto c = run("circle", true, /*record=*/true);
    const auto& m = c.metrics;
    *circle_energy_per_m_J = m.Number("energy_per_m_J");
    Table(r, {{"position RMS x, y, z [m]", V(m.Vector("pos_rms_m")), "0.0466, 0.0478, 0.0209"},
              {"position max x, y, z [m]", V(m.Vector("pos_max_m")), "0.0885, 0.0973, 0.0479"},
              {"attitude RMS roll, pitch, yaw [rad]", V(m.Vector("att_rms_rad")), "0.0154, 0.00057, 0.0411"},
              {"attitude max roll, pitch, yaw [rad]", V(m.Vector("att_max_rad")), "0.0402, 0.0132, 0.0858"},
              {"mean power [W]", N(m.Number("mean_power_W")), "1025"},
              {"energy per metre [J/m]", N(m.Number("energy_per_m_J")), "5438"},
              {"landed", m.Raw("landed"), "-"}});
    report::Timing(r, m);
    r << "![circle](circle/circle.png)\n\n";
    report::RecordingLine(r, m, "circle");
  }
  {
    const auto t = run("aerial_transform", true);
    const auto& m = t.metrics;
    Table(r, {{"position RMS x, y, z [m]", V(m.Vector("pos_rms_m")), "0.00971, 0.0171, 0.0179"},
              {"attitude RMS roll, pitch, yaw [rad]", V(m.Vector("att_rms_rad")), "-"},
              {"max thrust [N]", N(m.Number("max_thrust_N")), "~23 (of 26.5)"},
              {"thrust margin", N(m.Number("thrust_margin_frac")), "~0.13"},
              {"shapes reached, landed", m.Raw("shapes_reached") + ", " + m.Raw("landed"), "-"}});
    report::Timing(r, m);
    r << "![aerial_transform](aerial_transform/aerial_transform.png)\n\n";
  }
  {
    const auto f = run("failsafe_mocap_loss", true);
    r << "The twin stops sending mocap 12 s into the mission. Expected: estimator unhealthy after 0.5 s, supervisor "
         "FORCE_LANDING, "
      << "bridge sends FORCE_LANDING to the board before the board's own 500 ms failsafe, touchdown on the IMU, motors "
         "disarmed.\n\n"
      << f.summary << "\n\n```\n"
      << f.metrics.Json() << "```\n";
  }
  return all;
}

}  // namespace delta::tools
