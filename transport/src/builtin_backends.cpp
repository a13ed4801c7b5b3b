// Part of adaptarm::transport_all: the one place that knows which DDS backends were built.

#include "adaptarm/transport/builtin_backends.hpp"

#include "adaptarm/transport/backend_registry.hpp"

#ifdef ADAPTARM_HAVE_FASTDDS
#include "fastdds/fastdds_backend.hpp"
#endif
#ifdef ADAPTARM_HAVE_CYCLONEDDS
#include "cyclonedds/cyclonedds_backend.hpp"
#endif

namespace adaptarm::transport {

void register_builtin_backends() {
#ifdef ADAPTARM_HAVE_FASTDDS
  register_backend(Vendor::kFastDds, &detail::make_fastdds_participant);
#endif
#ifdef ADAPTARM_HAVE_CYCLONEDDS
  register_backend(Vendor::kCycloneDds, &detail::make_cyclonedds_participant);
#endif
}

}  // namespace adaptarm::transport
