#pragma once
// Internal: entry point of the Cyclone DDS backend (adaptarm_transport_cyclonedds).

#include <memory>

#include "adaptarm/transport/participant.hpp"

namespace adaptarm::transport::detail {

std::unique_ptr<Participant> make_cyclonedds_participant(const TransportConfig& config);

}  // namespace adaptarm::transport::detail
