// delta param get COMPONENT NAME | set COMPONENT NAME VALUE | dump [COMPONENT] | describe COMPONENT
#include <chrono>
#include <cstdio>
#include <thread>

#include <unistd.h>

#include "cli_args.hpp"
#include "commands.hpp"
#include "delta/runtime/error.hpp"
#include "delta/runtime/logging.hpp"
#include "delta/runtime/topic.hpp"
#include "usage.hpp"

namespace delta::tools {

namespace {

template <size_t N>
void Copy(char (&dst)[N], const std::string& s) {
  if (s.size() >= N) throw runtime::ConfigError("'" + s + "' is longer than " + std::to_string(N - 1) + " characters");
  std::snprintf(dst, N, "%s", s.c_str());
}

}  // namespace

int CmdParam(int argc, char** argv) {
  auto flags = kDdsFlags;
  flags.push_back("--timeout");
  Args a(argc, argv, 2, flags, {});
  runtime::ConfigureLogging(a.Get("--log-level", "warn"));
  const auto& pos = a.positional();
  const std::string usage = Usage("param");
  if (pos.empty()) throw runtime::ConfigError(usage);
  auto req = std::make_unique<msg::ParamRequest>();
  const std::string& op = pos[0];
  if (op == "get" && pos.size() == 3) {
    req->op = delta_msg_PARAM_GET;
    Copy(req->component, pos[1]);
    Copy(req->name, pos[2]);
  } else if (op == "set" && pos.size() == 4) {
    req->op = delta_msg_PARAM_SET;
    Copy(req->component, pos[1]);
    Copy(req->name, pos[2]);
    Copy(req->value_yaml, pos[3]);
  } else if (op == "dump" && pos.size() <= 2) {
    req->op = delta_msg_PARAM_DUMP;
    if (pos.size() == 2) Copy(req->component, pos[1]);
  } else if (op == "describe" && pos.size() == 2) {
    req->op = delta_msg_PARAM_DESCRIBE;
    Copy(req->component, pos[1]);
  } else {
    throw runtime::ConfigError(usage);
  }
  runtime::Participant p(DdsFromArgs(a), {"delta-cli", ""});
  runtime::Writer<msg::ParamRequest> w(p, msg::topic::kParamRequest, msg::QosClass::kRequest);
  runtime::Reader<msg::ParamResponse> r(p, msg::topic::kParamResponse, msg::QosClass::kRequest);
  const std::string client = "cli-" + std::to_string(getpid());
  Copy(req->client, client);
  req->request_id = 1;
  const double timeout = a.GetDouble("--timeout", 2.0);
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  // Wait for the hosts' parameter services to be matched before asking.
  while (w.matched() == 0 && elapsed() < timeout) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  if (w.matched() == 0) {
    std::fprintf(stderr, "delta param: no parameter service on domain %d within %.1f s\n", p.config().domain_id,
                 timeout);
    return 1;
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(100));  // let every host's reader match
  w.Write(*req);
  int answers = 0, failures = 0;
  std::vector<runtime::Received<msg::ParamResponse>> buf;
  const bool all = req->component[0] == '\0';
  while (elapsed() < timeout && (all || answers == 0)) {
    buf.clear();
    r.Take(buf, 64);
    for (const auto& rr : buf) {
      const auto& resp = rr.value;
      if (client != resp.client) continue;
      ++answers;
      if (!resp.ok) {
        ++failures;
        std::fprintf(stderr, "delta param %s: %s\n", op.c_str(), resp.error);
      } else if (op == "set") {
        std::printf("%s.%s := %s (applied before the next tick)\n", resp.component, req->name, resp.text);
      } else {
        std::printf("%s\n", resp.text);
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (answers == 0) {
    std::fprintf(stderr, "delta param %s: component '%s' did not answer within %.1f s\n", op.c_str(), req->component,
                 timeout);
    return 1;
  }
  return failures ? 1 : 0;
}

}  // namespace delta::tools
