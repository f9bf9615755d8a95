// grasp_mass_sweep: the grasping flight with heavier and heavier boxes (0.2 to 1.6 kg in 0.2 kg
// steps, the same box otherwise, the same seed), beside the payload analysis for the shape that
// holds it (delta analyze payload's check at the box's width): up to which mass the twin carries
// it, why the next fails (the grip check: the servos' squeeze cannot carry it with the margin;
// the payload pre-check; a slip or a rotor's margin in flight), whether every run ended landed,
// and the analysed limit at the sponge's friction and at the floor's.
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "delta/allocation/grasp_payload.hpp"
#include "delta/model/grasp_geometry.hpp"
#include "scenario/grasp_flight.hpp"
#include "tool_paths.hpp"

namespace delta::tools {

namespace {

// The payload analysis at the shape that closes the end links on `width_m`.
double AnalysedLimitKg(const model::RobotDescription& d, double width_m, double mu) {
  std::string why;
  const auto q = model::EqualJointsForGap(d, width_m, &why);
  if (!q) return NAN;
  model::Kinematics k(d);
  model::ComputeKinematics(d, k, *q, Eigen::VectorXd::Zero(d.link_count()));
  allocation::FlightAllocator alloc(d.link_count());
  return allocation::MaxGraspPayloadKg(d, k, alloc, mu);
}

}  // namespace

ScenarioResult RunGraspMassSweep(const runtime::DdsConfig& dds, const std::string& out, const ScenarioOptions& opt) {
  std::filesystem::create_directories(out);
  const model::RobotDescription d = model::LoadRobotDescription(SourceDir() + "/config/robot_delta.yaml");
  const BoxObject box = PrepareBox(opt, out);
  std::ofstream csv(out + "/mass_sweep.csv");
  csv << "mass_kg,completed,landed,max_pos_err_m,max_att_err_rad,box_slip_m,thrust_margin_frac,failure\n";
  double passed_up_to = 0.0, first_failure = NAN;
  bool all_landed = true;
  std::string first_reason;
  for (int i = 1; i <= 8; ++i) {
    ScenarioOptions o = opt;
    o.object_mass_kg = 0.2 * i;
    char dir[32];
    std::snprintf(dir, sizeof dir, "/mass_%.1f", o.object_mass_kg);
    const ScenarioResult r = RunGraspFlight(dds, out + dir, o);
    const auto num = [&](const char* k) { return r.metrics.Raw(k).empty() ? std::string("nan") : r.metrics.Raw(k); };
    const bool landed = r.metrics.Raw("landed") == "true";  // refused or failed, it must end landed
    all_landed = all_landed && landed;
    csv << o.object_mass_kg << "," << r.passed << "," << landed << "," << num("max_pos_err_m") << ","
        << num("max_att_err_rad") << "," << num("box_slip_m") << "," << num("thrust_margin_frac") << ",\"" << r.failure
        << "\"\n";
    std::printf("grasp_mass_sweep: %.1f kg %s%s\n", o.object_mass_kg,
                r.passed ? "carried" : "failed: ", r.failure.c_str());
    if (r.passed && std::isnan(first_failure)) passed_up_to = o.object_mass_kg;
    if (!r.passed && std::isnan(first_failure)) first_failure = o.object_mass_kg, first_reason = r.failure;
  }
  ScenarioResult res;
  res.name = "grasp_mass_sweep";
  auto& m = res.metrics;
  const double sponge = AnalysedLimitKg(d, box.width_m, 1.0), floor_mu = AnalysedLimitKg(d, box.width_m, d.friction_mu);
  m.Set("scenario", "grasp_mass_sweep");
  m.Set("box_width_m", box.width_m);
  m.Set("carried_up_to_kg", passed_up_to);
  m.Set("first_failure_kg", first_failure);
  if (!first_reason.empty()) m.Set("first_failure_reason", first_reason);
  m.Set("analysed_limit_kg", sponge);
  m.Set("analysed_limit_kg_floor_mu", floor_mu);
  m.Set("every_run_landed", all_landed);
  // Done when the paper's box is carried and every heavier one is carried, or refused or failed
  // with the robot landed: the limit is found safely. The numbers say how near it is the analysis.
  res.passed = passed_up_to >= 0.2 - 1e-9 && all_landed;
  m.Set("completed", res.passed);
  char b[256];
  std::snprintf(b, sizeof b,
                "grasp_mass_sweep: carried up to %.1f kg, first failure at %.1f kg (%s); analysed limit %.3f kg "
                "(mu 1, sponge), %.3f kg (mu %.2f)",
                passed_up_to, first_failure, first_reason.c_str(), sponge, floor_mu, d.friction_mu);
  res.summary = b;
  if (!res.passed)
    res.failure =
        all_landed ? "the paper's 0.2 kg box was not carried" : "a run did not end landed (see mass_sweep.csv)";
  return res;
}

}  // namespace delta::tools
