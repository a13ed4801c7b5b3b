#pragma once
// Link adaptarm::transport_all and call this once in main() before make_participant().

namespace adaptarm::transport {

/// Registers every DDS backend this build contains (Fast DDS and/or Cyclone DDS). Idempotent.
/// An explicit call rather than static initialisers, which a static link would drop.
void register_builtin_backends();

}  // namespace adaptarm::transport
