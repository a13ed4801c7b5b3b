#pragma once
// For backend implementers: how a vendor backend makes itself available to make_participant().

#include <memory>

#include "adaptarm/transport/participant.hpp"

namespace adaptarm::transport {

using ParticipantFactory = std::unique_ptr<Participant> (*)(const TransportConfig& config);

/// Registers (or replaces) the factory of a vendor. Thread-safe; normally called once per vendor
/// by register_builtin_backends(). The in-memory backend is always registered.
void register_backend(Vendor vendor, ParticipantFactory factory);

}  // namespace adaptarm::transport
