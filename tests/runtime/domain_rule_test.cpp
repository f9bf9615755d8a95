// The one DDS domain rule of every verb (tools/host/cli_args.hpp): --domain, then the bringup's
// domain_id, then DELTA_DOMAIN_ID, then 0. No verb keeps a default domain of its own (scenario
// used 23, demo 17, bench 91, overriding DELTA_DOMAIN_ID, so `delta topic echo` could not see a
// scenario).
#include <cstdlib>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli_args.hpp"
#include "delta/core/error.hpp"

namespace delta::tools {
namespace {

int DomainFor(std::vector<std::string> words, int bringup_domain = -1) {
  std::vector<char*> argv;
  for (auto& w : words) argv.push_back(w.data());
  const Args a(static_cast<int>(argv.size()), argv.data(), 1, kDdsFlags, {});
  return DdsFromArgs(a, bringup_domain).domain_id;
}

class DomainRule : public ::testing::Test {
 protected:
  void SetUp() override {
    if (const char* v = std::getenv("DELTA_DOMAIN_ID")) saved_ = v;
    unsetenv("DELTA_DOMAIN_ID");
  }
  void TearDown() override {
    if (saved_.empty())
      unsetenv("DELTA_DOMAIN_ID");
    else
      setenv("DELTA_DOMAIN_ID", saved_.c_str(), 1);
  }
  std::string saved_;
};

TEST_F(DomainRule, FlagThenBringupThenEnvironmentThenZero) {
  EXPECT_EQ(DomainFor({"delta"}), 0);
  setenv("DELTA_DOMAIN_ID", "42", 1);
  EXPECT_EQ(DomainFor({"delta"}), 42) << "the environment when nothing else says";
  EXPECT_EQ(DomainFor({"delta"}, 5), 5) << "a bringup's domain_id over the environment";
  EXPECT_EQ(DomainFor({"delta", "--domain", "7"}, 5), 7) << "the flag over everything";
}

TEST_F(DomainRule, AnInvalidDomainIsAnErrorNamingWhereItCameFrom) {
  EXPECT_THROW(DomainFor({"delta", "--domain", "x"}), core::ConfigError);
  setenv("DELTA_DOMAIN_ID", "-3", 1);
  try {
    DomainFor({"delta"});
    FAIL() << "a negative DELTA_DOMAIN_ID was accepted";
  } catch (const core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("DELTA_DOMAIN_ID"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace delta::tools
