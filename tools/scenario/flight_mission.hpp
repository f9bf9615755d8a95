#pragma once
// Steps shared by the flight scenarios: take off through the supervisor, land, and the metrics
// block every scenario's metrics.json carries (seed, timing, allocation and chain latency).
#include <string>
#include <vector>

#include "scenario/flight_recorder.hpp"
#include "scenario/scenario_metrics.hpp"
#include "scenario/scenario_session.hpp"

namespace delta::tools {

// Waits for the stack, arms, takes off and waits for HOVER, pumping `rec` throughout. On success
// `takeoff_from` is the CoG position on the ground; false with the reason otherwise.
bool TakeOff(ScenarioSession& s, FlightRecorder& rec, Eigen::Vector3d* takeoff_from, double* yaw, std::string* why);
// Lands and waits for ARM_OFF; false with the reason otherwise. `each(t)` every tick after the
// recorder's pump (a mission's own measurements).
bool Land(ScenarioSession& s, FlightRecorder& rec, std::string* why, const std::function<void(double)>& each = {});
// Hovers for `seconds` at `ref`, pumping `rec`.
void Hold(ScenarioSession& s, FlightRecorder& rec, double seconds);
// Waits until every joint is within 0.03 rad of `q` (the servos slew at their rate limit);
// `each(t)` every tick (the recorder's pump, a mission's stream).
bool WaitJoints(ScenarioSession& s, const std::vector<double>& q, double timeout_s,
                const std::function<void(double)>& each);
bool WaitJoints(ScenarioSession& s, FlightRecorder& rec, const std::vector<double>& q, double timeout_s);
// seed, sim/wall seconds, real-time factor, allocation_p99_us, chain_latency_{p50,p99}_us.
void CommonMetrics(ScenarioSession& s, const FlightRecorder& rec, Metrics& m);
// The block every flight mission reports: scenario, landed, pos_rms_m, pos_max_m, att_rms_rad,
// att_max_rad, mean_power_W.
void FlightMetrics(const std::string& scenario, bool landed, const TrackingStats& t, Metrics& m);
// Runs tools/analysis/plot_scenario.py on DIR/<name>.csv; false when it could not plot.
bool PlotScenario(const std::string& out, const std::string& name);

}  // namespace delta::tools
