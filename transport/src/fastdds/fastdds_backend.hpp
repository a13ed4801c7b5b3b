#pragma once
// Internal: entry point of the Fast DDS backend (adaptarm_transport_fastdds).

#include <memory>

#include "adaptarm/transport/participant.hpp"

namespace adaptarm::transport::detail {

/// Participant profile name looked up in TransportConfig::vendor_config_file.
inline constexpr const char* kFastDdsParticipantProfile = "adaptarm_participant";

std::unique_ptr<Participant> make_fastdds_participant(const TransportConfig& config);

}  // namespace adaptarm::transport::detail
