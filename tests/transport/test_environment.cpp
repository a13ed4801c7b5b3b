// ADAPTARM_DOMAIN_ID (transport::environment_domain_id): the domain of every process whose
// --domain does not say otherwise.
#include <gtest/gtest.h>

#include <cstdlib>
#include <stdexcept>
#include <string>

#include "adaptarm/transport/participant.hpp"

namespace adaptarm::transport {
namespace {

class DomainEnvironment : public ::testing::Test {
 protected:
  void TearDown() override { ::unsetenv("ADAPTARM_DOMAIN_ID"); }
  static void set(const char* value) { ::setenv("ADAPTARM_DOMAIN_ID", value, 1); }
};

TEST_F(DomainEnvironment, UnsetOrEmptyIsNoDomain) {
  ::unsetenv("ADAPTARM_DOMAIN_ID");
  EXPECT_EQ(environment_domain_id(), std::nullopt);
  set("");
  EXPECT_EQ(environment_domain_id(), std::nullopt);
}

TEST_F(DomainEnvironment, TakesEveryRtpsDomain) {
  for (int domain : {0, 7, 232}) {
    set(std::to_string(domain).c_str());
    EXPECT_EQ(environment_domain_id(), domain);
  }
}

TEST_F(DomainEnvironment, RefusesWhatIsNotADomainNamingVariableAndValue) {
  for (const char* bad : {"abc", "233", "-1", "7x", " 7", "+7", "1e2", "99999999999"}) {
    set(bad);
    try {
      (void)environment_domain_id();
      ADD_FAILURE() << "accepted ADAPTARM_DOMAIN_ID=" << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("ADAPTARM_DOMAIN_ID='" + std::string(bad) + "'"), std::string::npos)
          << e.what();
    }
  }
}

// Domain 133's ports (40650-40899) are where a demo run once lost "address in use" to another
// socket: in Linux's default ephemeral range 32768-60999, so the processes warn; 0-100 and
// 215-232 lie outside it (101's block, 32650-32899, reaches into it from its 60th participant).
TEST(EphemeralPorts, ADomainWhosePortsLieInTheEphemeralRangeIsWarnedAboutNamingPortsAndRange) {
  const PortRange linux_default{32768, 60999};
  const auto warning = ephemeral_port_warning(133, linux_default);
  ASSERT_TRUE(warning.has_value());
  EXPECT_NE(warning->find("DDS domain 133"), std::string::npos) << *warning;
  EXPECT_NE(warning->find("40650-40899"), std::string::npos) << *warning;
  EXPECT_NE(warning->find("32768-60999"), std::string::npos) << *warning;
  for (int domain : {0, 50, 100, 101, 214})
    EXPECT_EQ(ephemeral_port_warning(domain, linux_default).has_value(), domain >= 101) << domain;
  for (int domain : {215, 232}) EXPECT_FALSE(ephemeral_port_warning(domain, linux_default)) << domain;
  EXPECT_TRUE(ephemeral_port_warning(0, {7000, 8000}));  // a host whose range starts low
}

}  // namespace
}  // namespace adaptarm::transport
