#include "adaptarm/recorder/topic_schemas.hpp"

namespace adaptarm::recorder {

std::string schema_name_of(std::string_view type_name) {
  return "adaptarm::msg::" + std::string(type_name);
}

}  // namespace adaptarm::recorder
