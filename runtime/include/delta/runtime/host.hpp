#pragma once
// A host process: instantiates registered components, binds their parameters, attaches their
// ports to DDS, builds the executors, and runs them (each on its own thread), plus one
// housekeeping thread for heartbeats, executor statistics and the parameter service.
// The same components run all in one process (a container) or one per process.
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "delta/runtime/bringup.hpp"
#include "delta/runtime/executor.hpp"
#include "delta/runtime/participant.hpp"
#include "delta/runtime/registry.hpp"

namespace delta::runtime {

struct HostOptions {
  std::string process;  // process name (participant, heartbeats)
  std::vector<ComponentInstance> components;
  std::vector<ExecutorConfig> executors;  // steps not listed get a default executor each
  std::vector<std::string> param_files;
  std::vector<std::string> overrides;
  bool sim_time = false;
  // Simulated time only: no executor threads; the caller steps the executors (the simulator
  // hosting the stack in its own process, LockstepMaster::AddLocal with sim_clock(i)).
  bool external_stepping = false;
};

// The host options of process `process` of `bringup` (components, executors, parameter files,
// overrides, simulated time). Throws ConfigError for a process that runs a command.
HostOptions HostOptionsFor(const Bringup& bringup, const ProcessConfig& process);

struct HostedComponent {
  ComponentRecord record;
  ComponentHealth health;
  Executor* executor = nullptr;
};

class Host {
 public:
  // Builds everything; throws ConfigError (parameters, executors, ports) or DdsError.
  Host(const HostOptions& options, const ComponentRegistry& registry, const DdsConfig& dds);
  ~Host();
  Host(const Host&) = delete;
  Host& operator=(const Host&) = delete;

  void Start();        // starts executor and housekeeping threads
  void RequestStop();  // thread-safe
  void Join();         // joins threads and deletes DDS entities

  const std::vector<std::unique_ptr<HostedComponent>>& components() const { return components_; }
  const std::vector<std::unique_ptr<Executor>>& executors() const { return executors_; }
  // The simulated-time clock of executors()[i] (sim_time only).
  ManualClock& sim_clock(size_t i) { return *sim_clocks_.at(i); }
  Participant& participant() { return *participant_; }
  bool failed() const { return failed_.load(); }

 private:
  void BuildExecutors(const std::vector<ExecutorConfig>& configs);
  void Housekeeping();
  void ServeParams(const msg::ParamRequest& req, Writer<msg::ParamResponse>& out);
  void PublishHeartbeats(Writer<msg::ComponentStatus>& w, delta_msg_ComponentState override_state, bool use_override);

  HostOptions options_;
  std::unique_ptr<Participant> participant_;
  std::vector<std::unique_ptr<HostedComponent>> components_;
  std::vector<std::unique_ptr<Executor>> executors_;
  std::vector<std::unique_ptr<ManualClock>> sim_clocks_;
  SteadyClock steady_;
  std::vector<std::thread> threads_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> failed_{false};
  dds_entity_t guard_ = 0;
  std::mutex param_mu_;  // ParameterSet values: written on executor threads, read here
};

// Blocks SIGINT/SIGTERM in the calling thread and every thread created afterwards (DDS threads
// included); call first in main() so that only RunHostUntilSignal's sigwait receives them.
void BlockStopSignals();
// A SIGINT or SIGTERM is pending (blocked by BlockStopSignals): a tool's loop polls it to stop.
bool StopSignalPending();
// Starts the host and runs it until SIGINT/SIGTERM or an executor failure; then stops it
// cleanly (DDS entities deleted, so peers see the exit at once). Returns the exit code.
int RunHostUntilSignal(Host& host);

}  // namespace delta::runtime
