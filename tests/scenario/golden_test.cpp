// Same seed, same numbers, across changes of the code that are meant to change nothing (a
// renovation of the layout, a refactoring, a dependency swap): two lockstep missions, a flight
// (hover) and a ground one (stand_up), against their recorded simulated metrics and CSV digests
// (tests/data/golden/, recorded with tools/analysis/record_golden.py). A real fix that changes a
// number re-records the file in a commit of its own that says which number and why.
#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <openssl/evp.h>
#include <sys/utsname.h>

#include "../component/host_fixture.hpp"
#include "metrics_file.hpp"
#include "scenario/scenario_result.hpp"

namespace delta::testing {
namespace {

using namespace std::chrono_literals;

std::string Sha256OfFile(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int n = 0;
  EVP_Digest(bytes.data(), bytes.size(), digest, &n, EVP_sha256(), nullptr);
  static const char* hex = "0123456789abcdef";
  std::string out;
  for (unsigned int i = 0; i < n; ++i) out += {hex[digest[i] >> 4], hex[digest[i] & 15]};
  return out;
}

class GoldenRun : public ::testing::TestWithParam<const char*> {};

TEST_P(GoldenRun, SameSeedGivesTheRecordedMetricsAndTrajectory) {
  const std::string golden_path = SourceDir() + "/tests/data/golden/" + GetParam() + ".json";
  std::ifstream g(golden_path);
  ASSERT_TRUE(g) << "cannot read " << golden_path;
  const nlohmann::json golden = nlohmann::json::parse(g);
  utsname u{};
  uname(&u);
  if (golden["machine"].get<std::string>() != u.machine) {
    GTEST_SKIP() << golden_path << " was recorded on " << golden["machine"] << ", this is " << u.machine
                 << ": floating point may round differently; record one for this machine with "
                    "tools/analysis/record_golden.py";
  }
  const std::string out = TempPath(std::string("golden_") + GetParam());
  // The scenario engine as a library, in this process (the stack it starts is separate processes).
  tools::ScenarioOptions o;
  o.seed = golden["seed"].get<unsigned>();
  for (const auto& f : golden["flags"]) {
    const std::string flag = f.get<std::string>();
    ASSERT_TRUE(flag == "--lockstep" || flag == "--container") << "a recorded flag this test does not know: " << flag;
    o.lockstep = true;
    o.container = o.container || flag == "--container";
  }
  const tools::ScenarioResult r = tools::RunScenario(golden["scenario"].get<std::string>(), TestDds(), out, o);
  ASSERT_TRUE(r.passed) << r.failure;
  const nlohmann::json metrics = SimulatedMetrics(MetricsFile(out + "/metrics.json").json());
  EXPECT_EQ(metrics, golden["metrics"]) << "differences (RFC 6902, recorded -> now):\n"
                                        << nlohmann::json::diff(golden["metrics"], metrics).dump(2);
  for (const auto& [csv, digest] : golden["csv_sha256"].items()) {
    EXPECT_EQ(Sha256OfFile(out + "/" + csv), digest.get<std::string>()) << csv << " differs from the recorded run";
  }
}

INSTANTIATE_TEST_SUITE_P(Recorded, GoldenRun, ::testing::Values("hover_lockstep_seed1", "stand_up_lockstep_seed1"),
                         [](const auto& info) { return std::string(info.param); });

}  // namespace
}  // namespace delta::testing
