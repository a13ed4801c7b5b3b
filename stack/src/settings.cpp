#include "adaptarm/stack/settings.hpp"

namespace adaptarm::stack {

std::string readers_missing(std::string_view topic, int matched, int wanted, const StackSettings& stack) {
  std::string out = std::string(topic) + " " + std::to_string(matched) + " of " + std::to_string(wanted) + " readers";
  if (!stack.roster.empty()) out += " (roster: " + stack.roster.reader_roles(topic) + ")";
  return out;
}

}  // namespace adaptarm::stack
