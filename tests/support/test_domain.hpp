// The DDS domain a test puts a participant or a process on, held to docs/testing.md's rule.
#pragma once

#include <stdexcept>
#include <string>

namespace adaptarm::testing {

/// Both vendors put domain d on UDP ports 7400 + 250·d + {0, 1, 10 + 2p, 11 + 2p} (the RTPS
/// default mapping, p = participant index). For d in 101..214 those lie in Linux's default
/// ephemeral range (32768–60999), where any socket on the machine may already hold one ("address
/// in use", or a participant silently on another port); above 232 they pass 65535. So tests use
/// 0..100 and 215..232 only (docs/testing.md "DDS domains"). Returns `domain`, or throws naming it.
inline int test_domain(int domain) {
  if (domain < 0 || (domain >= 101 && domain <= 214) || domain > 232)
    throw std::invalid_argument("test domain " + std::to_string(domain) +
                                ": outside 0..100 and 215..232, its UDP ports are in Linux's ephemeral range "
                                "or past 65535 (docs/testing.md)");
  return domain;
}

/// test_domain(domain) as the text a stack file or a --domain flag takes.
inline std::string test_domain_text(int domain) { return std::to_string(test_domain(domain)); }

}  // namespace adaptarm::testing
