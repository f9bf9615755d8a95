#pragma once
// A seed campaign: one scenario over many seeds, each run as its own `delta scenario run` (its
// own stack, DDS domain and output folder DIR/seed-N/), a few at a time. A seed succeeds when the
// mission completed (ended on the ground disarmed, its own pass condition met) and stayed in the
// flight envelope: take-off overshoot <= 0.05 m, no rotor pushing down by more than 0.5 N while
// flying, no vectoring step beyond the gimbal rate limit x command period. Writes DIR/summary.json
// and DIR/summary.md: success rate, failures grouped by reason with their seeds, and p50/p95/max
// of every numeric metric.
#include <string>
#include <vector>

namespace delta::tools {

struct CampaignOptions {
  std::string scenario;
  std::vector<unsigned> seeds;
  std::string out;
  std::vector<std::string> run_flags;  // passed to every run: --lockstep, --container, --profile ...
  int jobs = 1;
  int first_domain = 30;  // run k of the jobs in flight uses first_domain + k
  std::string partition;
};

// "A-B" (inclusive), "A,B,C" or "A"; throws runtime::ConfigError naming `flag` when it does not
// parse or is empty.
std::vector<unsigned> ParseSeedList(const std::string& text, const std::string& flag);

// Runs the campaign; returns the number of failed seeds.
int RunCampaign(const CampaignOptions& o);

}  // namespace delta::tools
