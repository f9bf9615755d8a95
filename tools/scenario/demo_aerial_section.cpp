#include "scenario/demo_aerial_section.hpp"

#include <fstream>
#include <sstream>

#include "scenario/demo_tables.hpp"
#include "scenario/scenario_result.hpp"

namespace delta::tools {

using report::N;
using report::Table;

namespace {

std::string Slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// The integrated transport: its phase timeline and the pass criteria.
bool WriteTransport(std::ostream& r, const runtime::DdsConfig& dds, const std::string& out, const ScenarioOptions& o) {
  r << "### transport (lockstep, `bringup/sim_manipulation_container.yaml`, config/scenes/transport.yaml)\n\n"
    << "The paper's integrated transport (`delta scenario run transport`): stand up, roll until link 3 carries the "
       "robot with the 0.1 kg tool within link 1's reach, MANIPULATION, the end effector onto the tool until the "
       "magnet picks it up (`delta cmd magnet on`; the twin's rule: within 1 cm and 0.05 m/s), down onto the frames, "
       "fly, fly to the person's hand 1.8 m up beside a ladder while the joints open, hand over after 1 s within "
       "0.15 m (`delta cmd magnet off handover`), back away and land; every phase within 60 s.\n\n";
  const ScenarioResult t = RunScenario("transport", dds, out + "/transport", o);
  const auto& m = t.metrics;
  if (!t.passed) r << "**FAILED: " << t.failure << "**\n\n";
  Table(r, {{"phases completed in order", std::to_string(m.Strings("phases").size()) + " of 7", "all"},
            {"tool on the magnet from the pick-up to the hand-over", m.Raw("tool_attached_until_handover"), "yes"},
            {"hand-over height [m] (magnet's point from the hand [m])",
             N(m.Number("handover_height_m")) + " (" + N(m.Number("handover_distance_m")) + ")", "1.8 +- 0.15"},
            {"mean total thrust on the ground, in flight [N]",
             N(m.Number("mean_ground_thrust_N")) + ", " + N(m.Number("mean_flight_thrust_N")), "smaller on the ground"},
            {"allocator fallbacks (fraction of results)", N(m.Number("allocator_fallback_frac")), "- (ours: <= 0.01)"},
            {"largest rotor thrust [N]", N(m.Number("max_thrust_N")), "- (limit 26.5)"},
            {"touchdown speed [m/s]", N(m.Number("touchdown_speed_mps")), "-"}});
  r << "Phases: ";
  for (const auto& p : m.Strings("phase_timeline")) r << "`" << p << "` ";
  r << "\n\n";
  report::Timing(r, m);
  r << "![transport](transport/transport.png)\n\n";
  return t.passed;
}

}  // namespace

bool WriteAerialSection(std::ostream& r, const runtime::DdsConfig& dds, const std::string& out, unsigned seed) {
  r << "\n## Aerial manipulation in the SIL twin\n\n"
    << "The paper's grasping flight (`delta scenario run grasp-flight`, config/scenes/grasp_flight.yaml): a hand "
       "holds the 200 g box (200 x 150 x 100 mm, sponge) where the robot comes down on it with its end links open; "
       "the supervisor closes them by the box's width with its mass (`delta cmd grasp 0.15 0.2`), the hand lets go "
       "once both links press on it, the robot carries it through a 0.5 m xy step and a 0.5 rad yaw step and lands "
       "holding it. Errors from the let-go to the landing.\n\n";
  ScenarioOptions o{seed, true, true, "", false, true};
  const ScenarioResult g = RunScenario("grasp_flight", dds, out + "/grasp_flight", o);
  const auto& m = g.metrics;
  r << "### grasp_flight (lockstep, `bringup/sim_container.yaml`)"
    << (g.passed ? "" : " — **FAILED: " + g.failure + "**") << "\n\n";
  Table(r, {{"max CoG position error [m]", N(m.Number("max_pos_err_m")), "< 0.15"},
            {"max attitude error [rad]", N(m.Number("max_att_err_rad")), "< 0.15"},
            {"box slip on link 1 [m], [rad]", N(m.Number("box_slip_m")) + ", " + N(m.Number("box_turn_rad")),
             "- (ours: <= 0.02, 0.1)"},
            {"thrust margin", N(m.Number("thrust_margin_frac")), "- (ours: >= 0.10)"},
            {"thrust change at the let-go, rotors 1, 2, 3 [N]", report::V(m.Vector("release_thrust_change_N")),
             "1 and 3 rise, 2 falls"},
            {"box mass from the thrust at hover, given [kg]",
             N(m.Number("thrust_estimated_mass_kg")) + ", " + N(m.Number("box_mass_kg")),
             "- (measured inertia added at the release)"},
            {"landed holding the box", m.Raw("landed_holding"), "-"}});
  report::Timing(r, m);
  r << "![grasp_flight](grasp_flight/grasp_flight.png)\n\n";
  const ScenarioResult s = RunScenario("grasp_mass_sweep", dds, out + "/grasp_mass_sweep", o);
  r << "### grasp_mass_sweep" << (s.passed ? "" : " — **FAILED: " + s.failure + "**") << "\n\n"
    << "The same flight with the box from 0.2 to 1.6 kg (the grip check: the squeeze the servos' loads report must "
       "carry the mass twice over at mu 1; the payload pre-check: the analysis of `delta analyze payload` at the "
       "holding shape). "
    << s.summary << "\n\n```\n"
    << Slurp(out + "/grasp_mass_sweep/mass_sweep.csv") << "```\n\n";
  const bool transported = WriteTransport(r, dds, out, o);
  return g.passed && s.passed && transported;
}

}  // namespace delta::tools
