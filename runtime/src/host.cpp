#include "delta/runtime/host.hpp"

#include <cstdio>
#include <set>

#include <signal.h>
#include <unistd.h>

#include "delta/runtime/command_claims.hpp"
#include "delta/runtime/logging.hpp"

namespace delta::runtime {

namespace {

template <size_t N>
void Copy(char (&dst)[N], const std::string& s) {
  std::snprintf(dst, N, "%s", s.c_str());
}

std::pair<std::string, std::string> SplitDot(const std::string& s) {
  const auto dot = s.find('.');
  if (dot == std::string::npos) return {s, ""};
  return {s.substr(0, dot), s.substr(dot + 1)};
}

// An executor's activation: what its members declare, with the bringup's overrides applied.
struct ResolvedActivation {
  Activation activation;
  const ComponentRecord* trigger_owner = nullptr;  // whose input activation.trigger_input names
};

std::string Describe(const Activation& a) {
  std::string d = a.trigger_input.empty() ? "period" : "trigger '" + a.trigger_input + "'";
  if (a.trigger_every > 1) d += " every " + std::to_string(a.trigger_every);
  if (a.period) d += (a.trigger_input.empty() ? " " : ", watchdog ") + std::to_string(a.period->count() / 1000) + " us";
  return d;
}

ResolvedActivation ResolveActivation(const ExecutorConfig& cfg, const std::vector<ExecutorMember>& members,
                                     const std::string& where) {
  ResolvedActivation r{members.front().step->activation, members.front().component};
  const bool overridden = cfg.period.has_value() || cfg.trigger.has_value();
  for (const auto& m : members) {
    const bool same =
        m.step->activation == r.activation && (r.activation.trigger_input.empty() || m.component == r.trigger_owner);
    if (!same && !overridden) {
      throw ConfigError(where + ": its members declare different activations ('" + members.front().component->name +
                        "." + members.front().step->name + "': " + Describe(r.activation) + "; '" + m.component->name +
                        "." + m.step->name + "': " + Describe(m.step->activation) +
                        "); give the executor's trigger (and watchdog_ms) or period_ms");
    }
  }
  if (cfg.period) {
    r.activation = Activation{cfg.period, "", 1};
    r.trigger_owner = nullptr;
  }
  if (cfg.trigger) {
    const auto [cname, input] = SplitDot(*cfg.trigger);
    const ComponentRecord* owner = nullptr;
    for (const auto& m : members) {
      if (m.component->name == cname) owner = m.component;
    }
    if (!owner) {
      throw ConfigError(where + ": trigger '" + *cfg.trigger + "': component '" + cname +
                        "' is not a member of this executor");
    }
    // A declared watchdog stays unless the bringup names its own.
    const auto watchdog = r.activation.trigger_input.empty() ? std::nullopt : r.activation.period;
    r.activation = Activation{watchdog, input, r.activation.trigger_input.empty() ? 1 : r.activation.trigger_every};
    r.trigger_owner = owner;
  }
  if (cfg.watchdog) {
    if (r.activation.trigger_input.empty())
      throw ConfigError(where + ": watchdog_ms needs a trigger (declared by the members or given here)");
    r.activation.period = cfg.watchdog;
  }
  if (cfg.trigger_every) {
    if (r.activation.trigger_input.empty())
      throw ConfigError(where + ": every needs a trigger (declared by the members or given here)");
    r.activation.trigger_every = *cfg.trigger_every;
  }
  return r;
}

void ApplyActivation(const ResolvedActivation& r, ExecutorSpec& spec, const std::string& where) {
  spec.period = r.activation.period;
  spec.trigger_every = r.activation.trigger_every;
  if (r.activation.trigger_input.empty()) return;
  for (const auto& in : r.trigger_owner->inputs) {
    if (in->name() == r.activation.trigger_input) spec.trigger = in.get();
  }
  if (!spec.trigger) {
    throw ConfigError(where + ": trigger '" + r.trigger_owner->name + "." + r.activation.trigger_input +
                      "': component '" + r.trigger_owner->name + "' has no input '" + r.activation.trigger_input + "'");
  }
}

}  // namespace

Host::Host(const HostOptions& options, const ComponentRegistry& registry, const DdsConfig& dds) : options_(options) {
  if (options_.components.empty()) throw ConfigError("process '" + options_.process + "': no components to host");
  ParameterSources sources;
  for (const auto& f : options_.param_files) sources.AddFile(f);
  for (const auto& o : options_.overrides) sources.AddOverride(o);

  std::set<std::string> names;
  for (const auto& ci : options_.components) {
    if (!names.insert(ci.name).second)
      throw ConfigError("process '" + options_.process + "': component name '" + ci.name + "' used twice");
    auto hc = std::make_unique<HostedComponent>();
    registry.Declare(ci.type, ci.name, hc->record);
    hc->record.logger = MakeLogger(ci.name);
    hc->record.params.Bind(sources.For(ci.name), sources.Wildcard());
    hc->record.component->Configure();
    components_.push_back(std::move(hc));
  }
  // Strictness: a wildcard key nobody declares is a typo, not a no-op.
  for (const auto& [key, raw] : sources.Wildcard()) {
    bool used = false;
    for (const auto& hc : components_) used = used || hc->record.params.Find(key);
    if (!used)
      throw ConfigError(raw.origin + ": '/**' parameter '" + key + "' is declared by no component of process '" +
                        options_.process + "'");
  }
  for (const auto& comp : sources.Components()) {
    if (!names.count(comp)) {
      MakeLogger(options_.process)->debug("parameters for '{}' ignored: not a component of this process", comp);
    }
  }
  CommandTopicClaims claims("process '" + options_.process + "'");
  for (const auto& hc : components_) claims.Claim(hc->record.name, hc->record);
  participant_ = std::make_unique<Participant>(dds, ParticipantIdentity{options_.process, ""});
  for (auto& hc : components_) {
    for (auto& in : hc->record.inputs) in->Attach(*participant_, options_.sim_time);
    for (auto& out : hc->record.outputs) out->Attach(*participant_);
  }
  BuildExecutors(options_.executors);
  guard_ = CheckDds(dds_create_guardcondition(DDS_CYCLONEDDS_HANDLE), "creating host guard condition");
}

Host::~Host() {
  RequestStop();
  Join();
  if (guard_ > 0) dds_delete(guard_);
}

void Host::BuildExecutors(const std::vector<ExecutorConfig>& configs) {
  auto find_component = [&](const std::string& name, const std::string& where) -> HostedComponent& {
    for (auto& hc : components_) {
      if (hc->record.name == name) return *hc;
    }
    throw ConfigError(where + ": no component '" + name + "' in process '" + options_.process + "'");
  };
  std::set<const StepSpec*> assigned;
  auto make = [&](ExecutorSpec spec) {
    const Clock* clock = &steady_;
    if (options_.sim_time) {
      sim_clocks_.push_back(std::make_unique<ManualClock>());
      clock = sim_clocks_.back().get();
    }
    auto ex = std::make_unique<Executor>(std::move(spec), *clock, options_.sim_time);
    for (auto& m : ex->spec().members) {
      for (auto& hc : components_) {
        if (&hc->record == m.component) {
          if (hc->executor && hc->executor != ex.get()) {
            throw ConfigError("executor '" + ex->name() + "': component '" + hc->record.name +
                              "' already runs in executor '" + hc->executor->name() +
                              "' (all steps of a component share one executor)");
          }
          hc->executor = ex.get();
        }
      }
    }
    executors_.push_back(std::move(ex));
  };
  for (const auto& cfg : configs) {
    const std::string where = "executor '" + cfg.name + "'";
    ExecutorSpec spec;
    spec.name = options_.process + "/" + cfg.name;
    spec.mode = cfg.mode == "let" ? OutputMode::kLet : OutputMode::kChain;
    spec.thread = cfg.thread;
    for (const auto& member : cfg.members) {
      auto [cname, step] = SplitDot(member);
      auto& hc = find_component(cname, where);
      bool found = false;
      for (const auto& s : hc.record.steps) {
        if (!step.empty() && s.name != step) continue;
        if (!assigned.insert(&s).second)
          throw ConfigError(where + ": step '" + cname + "." + s.name + "' is already in an executor");
        spec.members.push_back(ExecutorMember{&hc.record, &s, &hc.health});
        found = true;
      }
      if (!found) throw ConfigError(where + ": component '" + cname + "' has no step '" + step + "'");
    }
    ApplyActivation(ResolveActivation(cfg, spec.members, where), spec, where);
    make(std::move(spec));
  }
  // Steps not placed by the bringup get one executor each, with the step's declared activation.
  for (auto& hc : components_) {
    for (const auto& s : hc->record.steps) {
      if (assigned.count(&s)) continue;
      ExecutorSpec spec;
      spec.name = options_.process + "/" + hc->record.name + "." + s.name;
      spec.members.push_back(ExecutorMember{&hc->record, &s, &hc->health});
      ApplyActivation(ResolvedActivation{s.activation, &hc->record}, spec,
                      "component '" + hc->record.name + "': step '" + s.name + "'");
      make(std::move(spec));
    }
  }
}

HostOptions HostOptionsFor(const Bringup& bringup, const ProcessConfig& process) {
  if (process.components.empty()) throw ConfigError("process '" + process.name + "' runs a command, not components");
  HostOptions o;
  o.process = process.name;
  o.components = process.components;
  o.executors = process.executors;
  o.param_files = process.params;
  o.overrides = process.overrides;
  o.sim_time = bringup.sim_time;
  return o;
}

void Host::Start() {
  auto log = MakeLogger(options_.process);
  if (!options_.sim_time) {
    for (auto& hc : components_) {
      for (auto* io : hc->record.external_io) io->SetRunRequester(hc->executor);
    }
  }
  if (options_.external_stepping && !options_.sim_time)
    throw ConfigError("host '" + options_.process + "': external stepping needs simulated time");
  for (const auto& ex : executors_) {
    if (!options_.external_stepping || ex->spec().thread.empty()) continue;
    throw ConfigError(
        "executor '" + ex->name() +
        "': rt_priority/cpus need the executor's own thread, but this process is stepped by the simulator");
  }
  for (size_t i = 0; i < executors_.size() && !options_.external_stepping; ++i) {
    Executor* ex = executors_[i].get();
    ManualClock* sim = options_.sim_time ? sim_clocks_[i].get() : nullptr;
    threads_.emplace_back([this, ex, sim, log] {
      try {
        ApplyThreadPolicy(ex->spec().thread, "executor '" + ex->name() + "'");
        if (sim)
          ex->RunSimTime(*participant_, *sim);
        else
          ex->Run();
      } catch (const std::exception& e) {
        log->error("executor '{}' stopped: {}", ex->name(), e.what());
        failed_.store(true);
        RequestStop();
      }
    });
  }
  threads_.emplace_back([this] { Housekeeping(); });
  log->info("started {} component(s) in {} executor(s) on domain {}{}", components_.size(), executors_.size(),
            participant_->config().domain_id, options_.sim_time ? " (simulated time)" : "");
}

void Host::RequestStop() {
  if (stop_.exchange(true)) return;
  // Before the executors go: a component's I/O thread may still ask for a run.
  for (auto& hc : components_) {
    for (auto* io : hc->record.external_io) io->SetRunRequester(nullptr);
  }
  for (auto& ex : executors_) ex->Stop();
  if (guard_ > 0) dds_set_guardcondition(guard_, true);
}

void Host::Join() {
  for (auto& t : threads_) {
    if (t.joinable()) t.join();
  }
  threads_.clear();
}

void Host::PublishHeartbeats(Writer<msg::ComponentStatus>& w, delta_msg_ComponentState override_state,
                             bool use_override) {
  const Time now = steady_.Now();
  for (auto& hc : components_) {
    const auto h = hc->health.Get();
    msg::ComponentStatus s{};
    Copy(s.name, hc->record.name);
    s.header.stamp_ns = now.ns;
    s.header.sample_stamp_ns = now.ns;
    Copy(s.type, hc->record.type);
    Copy(s.process, options_.process);
    Copy(s.host, participant_->identity().host);
    s.pid = static_cast<int32_t>(getpid());
    s.state = use_override ? override_state : h.state;
    Copy(s.message, use_override ? std::string("shutting down") : h.message);
    s.tick_count = h.ticks;
    s.error_count = h.errors;
    w.Write(s);
  }
}

void Host::ServeParams(const msg::ParamRequest& req, Writer<msg::ParamResponse>& out) {
  for (auto& hc : components_) {
    const bool all = req.component[0] == '\0';
    if (!all && hc->record.name != req.component) continue;
    auto resp = std::make_unique<msg::ParamResponse>();
    resp->request_id = req.request_id;
    Copy(resp->client, req.client);
    Copy(resp->component, hc->record.name);
    auto& params = hc->record.params;
    try {
      std::string text;
      switch (req.op) {
        case delta_msg_PARAM_GET: {
          std::lock_guard l(param_mu_);
          text = FormatParamValue(params.Get(req.name));
          break;
        }
        case delta_msg_PARAM_DUMP: {
          std::lock_guard l(param_mu_);
          text = params.Dump();
          break;
        }
        case delta_msg_PARAM_DESCRIBE: {
          std::lock_guard l(param_mu_);
          text = params.Describe();
          break;
        }
        case delta_msg_PARAM_SET: {
          const std::string name = req.name;
          ParamValue v = params.Parse(name, req.value_yaml);
          text = FormatParamValue(v);
          HostedComponent* target = hc.get();
          // Applied by the owning executor between ticks, never under a running step.
          target->executor->Post([this, target, name, v] {
            {
              std::lock_guard l(param_mu_);
              target->record.params.Set(name, v);
            }
            target->record.component->OnParameterChanged(name);
          });
          break;
        }
      }
      resp->ok = true;
      Copy(resp->text, text);
      if (text.size() >= sizeof(resp->text)) {
        resp->ok = false;
        Copy(resp->error, "response text truncated (" + std::to_string(text.size()) + " bytes)");
      }
    } catch (const std::exception& e) {
      resp->ok = false;
      Copy(resp->error, e.what());
    }
    out.Write(*resp);
  }
}

void Host::Housekeeping() {
  auto log = MakeLogger(options_.process);
  try {
    Writer<msg::ComponentStatus> hb(*participant_, msg::topic::kComponentStatus, QosClass::kHeartbeat);
    Writer<msg::ExecutorStats> stats(*participant_, msg::topic::kExecutorStats, QosClass::kStream);
    Reader<msg::ParamRequest> preq(*participant_, msg::topic::kParamRequest, QosClass::kRequest);
    Writer<msg::ParamResponse> presp(*participant_, msg::topic::kParamResponse, QosClass::kRequest);
    dds_entity_t ws = CheckDds(dds_create_waitset(DDS_CYCLONEDDS_HANDLE), "creating housekeeping waitset");
    Entity ws_owner(ws);
    CheckDds(dds_waitset_attach(ws, guard_, 0), "attaching guard");
    Entity cond(CheckDds(dds_create_readcondition(preq.handle(), DDS_ANY_STATE), "param read condition"));
    CheckDds(dds_waitset_attach(ws, cond.get(), 1), "attaching param requests");
    std::vector<Received<msg::ParamRequest>> reqs;
    Time next_hb = steady_.Now();
    Time next_stats = next_hb;
    while (!stop_.load()) {
      const Time now = steady_.Now();
      if (now >= next_hb) {
        PublishHeartbeats(hb, delta_msg_COMP_ACTIVE, false);
        next_hb = now + kHeartbeatPeriod;
      }
      if (now >= next_stats) {
        for (auto& ex : executors_) {
          const auto s = ex->Stats();
          msg::ExecutorStats m{};
          Copy(m.name, ex->name());
          m.header.stamp_ns = now.ns;
          m.header.sample_stamp_ns = now.ns;
          m.ticks = s.ticks;
          m.overruns = s.overruns;
          m.skipped_activations = s.skipped;
          m.tick_mean_us = s.tick_mean_us;
          m.tick_max_us = s.tick_max_us;
          m.tick_p99_us = s.tick_p99_us;
          m.period_jitter_p99_us = s.jitter_p99_us;
          stats.Write(m);
        }
        next_stats = now + std::chrono::seconds(1);
      }
      const Time wake = std::min(next_hb, next_stats);
      CheckDds(dds_waitset_wait(ws, nullptr, 0, std::max<int64_t>(0, (wake - steady_.Now()).count())),
               "housekeeping wait");
      reqs.clear();
      preq.Take(reqs, 64);
      for (const auto& r : reqs) ServeParams(r.value, presp);
    }
    PublishHeartbeats(hb, delta_msg_COMP_STOPPING, true);
  } catch (const std::exception& e) {
    log->error("housekeeping stopped: {}", e.what());
  }
}

void BlockStopSignals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
}

bool StopSignalPending() {
  sigset_t set;
  sigpending(&set);
  return sigismember(&set, SIGINT) || sigismember(&set, SIGTERM);
}

int RunHostUntilSignal(Host& host) {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  host.Start();
  std::atomic<bool> done{false};
  std::thread waiter([&] {
    int sig = 0;
    sigwait(&set, &sig);
    if (!done.load()) host.RequestStop();
  });
  host.Join();
  done.store(true);
  // If the host stopped by itself (executor failure), release the signal waiter.
  kill(getpid(), SIGTERM);
  waiter.join();
  return host.failed() ? 3 : 0;
}

}  // namespace delta::runtime
