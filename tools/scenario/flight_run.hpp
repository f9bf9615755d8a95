#pragma once
// One flight scenario's run: its output folder, the session of the stack (lockstep runs get ten
// times the wall budget), the recorder, and the result that Finish completes with the common
// metrics, metrics.json and the plots.
#include <filesystem>
#include <string>

#include "scenario/flight_mission.hpp"
#include "scenario/scenario_result.hpp"

namespace delta::tools {

constexpr double kMaxThrustN = 26.5;  // per rotor, config/robot_delta.yaml

struct FlightRun {
  FlightRun(const runtime::DdsConfig& dds, const std::string& out, const std::string& name, const ScenarioOptions& opt,
            double duration_s)
      : dir(out),
        session(dds, {opt.seed,
                      opt.lockstep ? 10 * duration_s : duration_s,
                      TwinEnvironment(opt),
                      opt.lockstep,
                      opt.container,
                      opt.bringup,
                      false,
                      {},
                      "",
                      opt.record_file}),
        recorder(session, out + "/" + name + ".csv") {
    result.name = name;
  }
  // Finishes: common metrics, metrics.json, plots; `failure` empty means the mission completed.
  ScenarioResult Finish(const std::string& out, const std::string& failure) {
    result.failure = failure;
    result.metrics.Set("completed", failure.empty());
    if (!failure.empty()) result.metrics.Set("failure", failure);
    CommonMetrics(session, recorder, result.metrics);
    recorder.FlushCsv();
    result.metrics.Set("plotted", PlotScenario(out, result.name));
    result.metrics.WriteJson(out + "/metrics.json");
    return std::move(result);
  }
  struct OutDir {
    explicit OutDir(const std::string& d) { std::filesystem::create_directories(d); }
  } dir;
  ScenarioSession session;
  FlightRecorder recorder;
  ScenarioResult result;
};

}  // namespace delta::tools
