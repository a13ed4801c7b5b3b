#pragma once
// Test-name generator for suites parameterized by Compression ("None", "Zstd", "Lz4").

#include <gtest/gtest.h>

#include <string>

#include "adaptarm/recorder/mcap_types.hpp"

namespace adaptarm::recorder::testing {

inline std::string compression_test_name(const ::testing::TestParamInfo<Compression>& param) {
  switch (param.param) {
    case Compression::None: return "None";
    case Compression::Zstd: return "Zstd";
    case Compression::Lz4: return "Lz4";
  }
  return "Unknown";
}

inline const auto kAllCompressions =
    ::testing::Values(Compression::None, Compression::Zstd, Compression::Lz4);

}  // namespace adaptarm::recorder::testing
