#pragma once
// Internal: the in-memory backend (a process-wide bus keyed by domain, partition and topic).

#include <memory>

#include "adaptarm/transport/participant.hpp"

namespace adaptarm::transport::detail {

std::unique_ptr<Participant> make_in_memory_participant(const TransportConfig& config);

}  // namespace adaptarm::transport::detail
