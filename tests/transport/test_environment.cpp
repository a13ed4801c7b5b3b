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

}  // namespace
}  // namespace adaptarm::transport
