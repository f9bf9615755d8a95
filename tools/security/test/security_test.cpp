// delta security init without DDS: what it writes verifies against its CA, the grants give each
// identity what the deployment needs and no more, and an existing CA is not silently replaced.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <unistd.h>

#include "delta/msg/topics.hpp"
#include "delta/runtime/error.hpp"
#include "delta/runtime/security_config.hpp"
#include "pki.hpp"
#include "security_documents.hpp"
#include "security_init.hpp"

namespace delta::security {
namespace {

namespace fs = std::filesystem;

std::string Read(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

std::string NoCr(std::string s) {
  s.erase(std::remove(s.begin(), s.end(), '\r'), s.end());
  return s;
}

bool Has(const std::vector<std::string>& v, std::string_view s) { return std::find(v.begin(), v.end(), s) != v.end(); }

class SecurityInitTest : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = fs::temp_directory_path() / ("delta_security_" + std::to_string(getpid())); }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(SecurityInitTest, EveryIdentityAndBothDocumentsVerifyAgainstTheCaAndKeysAreOwnerOnly) {
  const auto files = InitSecurity(dir_.string(), {.domain = 7, .days = 30});
  EXPECT_EQ(files.size(), 2u + 2u * runtime::kSecurityIdentities.size() + 4u);
  const std::string ca = Read(dir_ / "ca_cert.pem");
  for (const auto id : runtime::kSecurityIdentities) {
    const auto f = runtime::IdentityFiles(dir_.string(), std::string(id));
    EXPECT_NO_THROW(VerifyCert(ca, Read(f.cert))) << id;
    EXPECT_EQ(fs::status(f.key).permissions() & fs::perms::all, fs::perms::owner_read | fs::perms::owner_write) << id;
  }
  EXPECT_EQ(NoCr(VerifySmime(ca, Read(dir_ / "governance.p7s"))), Read(dir_ / "governance.xml"));
  EXPECT_EQ(NoCr(VerifySmime(ca, Read(dir_ / "permissions.p7s"))), Read(dir_ / "permissions.xml"));
  // Cyclone reads S/MIME text, not DER.
  EXPECT_NE(Read(dir_ / "permissions.p7s").find("multipart/signed"), std::string::npos);
  EXPECT_NE(Read(dir_ / "governance.xml").find("<domains><id>7</id></domains>"), std::string::npos);
}

TEST_F(SecurityInitTest, AnIdentityOfAnotherCaAndATamperedDocumentAreRefused) {
  InitSecurity(dir_.string(), {});
  const std::string ca = Read(dir_ / "ca_cert.pem");
  const Credential rogue_ca = MakeCa("Elsewhere", "rogue CA", 30);
  const Credential mallory = MakeIdentity(rogue_ca, "DELTA", "delta-operator", 30, 2);
  EXPECT_THROW(VerifyCert(ca, CertPem(mallory.cert)), std::runtime_error);
  std::string p7s = Read(dir_ / "permissions.p7s");
  const auto at = p7s.find("delta/mode/command");
  ASSERT_NE(at, std::string::npos);
  p7s.replace(at, 5, "DELTA");
  EXPECT_THROW(VerifySmime(ca, p7s), std::runtime_error);
}

TEST_F(SecurityInitTest, AnExistingCaIsReplacedOnlyWithForce) {
  InitSecurity(dir_.string(), {});
  const std::string before = Read(dir_ / "ca_cert.pem");
  try {
    InitSecurity(dir_.string(), {});
    ADD_FAILURE() << "an existing CA was replaced without --force";
  } catch (const runtime::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("already holds a CA"), std::string::npos) << e.what();
  }
  EXPECT_EQ(Read(dir_ / "ca_cert.pem"), before);
  InitSecurity(dir_.string(), {.force = true});
  EXPECT_NE(Read(dir_ / "ca_cert.pem"), before);
  EXPECT_THROW(InitSecurity(dir_.string(), {.days = 0, .force = true}), runtime::ConfigError);
}

TEST(SecurityGrantsTest, OnlyTheOperatorCommandsAndOnlyTheOnboardIdentityDrivesTheBoard) {
  const auto op = PublishGrants("operator"), onboard = PublishGrants("onboard"), launcher = PublishGrants("launcher");
  for (auto t :
       {msg::topic::kModeCommand, msg::topic::kTeleop, msg::topic::kTrajectory, msg::topic::kEndEffectorTarget}) {
    EXPECT_TRUE(Has(op, t)) << t;
    EXPECT_FALSE(Has(onboard, t)) << t;
  }
  for (auto t : {msg::topic::kBoardCommand, msg::topic::kFlightCommand, msg::topic::kSetpoint}) {
    EXPECT_TRUE(Has(onboard, t)) << t;
    EXPECT_FALSE(Has(op, t)) << t;
  }
  EXPECT_EQ(launcher, std::vector<std::string>{std::string(msg::topic::kModeCommand)});
  // Every registered topic has a publisher: a topic added to the registry is granted to one.
  for (const auto& t : msg::KnownTopics()) EXPECT_TRUE(Has(op, t.name) || Has(onboard, t.name)) << t.name;
}

TEST(SecurityGrantsTest, EveryRuleCarriesThePartitionWildcardAndEachIdentityHasAGrant) {
  const std::string p = PermissionsXml(std::nullopt, "2026-01-01T00:00:00", "2027-01-01T00:00:00");
  size_t rules = 0, wildcards = 0;
  for (size_t at = 0; (at = p.find("<publish>", at)) != std::string::npos; ++at) ++rules;
  for (size_t at = 0; (at = p.find("<subscribe>", at)) != std::string::npos; ++at) ++rules;
  for (size_t at = 0; (at = p.find("<partition>*</partition>", at)) != std::string::npos; ++at) ++wildcards;
  EXPECT_EQ(rules, 2 * runtime::kSecurityIdentities.size());
  EXPECT_EQ(wildcards, rules);
  for (const auto id : runtime::kSecurityIdentities)
    EXPECT_NE(p.find("<subject_name>" + SubjectName(id) + "</subject_name>"), std::string::npos) << id;
  EXPECT_NE(p.find("<id_range><min>0</min><max>230</max></id_range>"), std::string::npos);
}

}  // namespace
}  // namespace delta::security
