#pragma once
// Internal: how a recording's samples were laid out. Each schema carries the IDL of the build that
// wrote it; fields today's types have and that IDL lacks are not in the bytes.

#include <cstdint>
#include <map>

#include "adaptarm/recorder/mcap_types.hpp"
#include "adaptarm/recorder/topic_schemas.hpp"
#include "adaptarm/transport/cdr.hpp"

namespace adaptarm::report {

/// The fields each schema of one recording lacks, read from its IDL once per schema.
class RecordedLayouts {
 public:
  const transport::AbsentFields& absent_in(const recorder::Schema& schema) {
    auto [entry, fresh] = absent_.try_emplace(schema.id);
    if (fresh) entry->second = transport::cdr_fields_absent_from(recorder::schema_text(schema));
    return entry->second;
  }

 private:
  std::map<std::uint16_t, transport::AbsentFields> absent_;
};

}  // namespace adaptarm::report
