#include "adaptarm/recorder/topic_schemas.hpp"

#include "adaptarm/recorder/mcap_types.hpp"

namespace adaptarm::recorder {

std::string schema_name_of(std::string_view type_name) {
  // A scoped name ("foxglove::FrameTransforms", a viewer channel) is its own schema name.
  if (type_name.find("::") != std::string_view::npos) return std::string(type_name);
  return "adaptarm::msg::" + std::string(type_name);
}

std::string_view schema_text(const Schema& schema) {
  return {reinterpret_cast<const char*>(schema.data.data()), schema.data.size()};
}

}  // namespace adaptarm::recorder
