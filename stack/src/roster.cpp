#include "adaptarm/stack/roster.hpp"

#include <stdexcept>

#include "adaptarm/transport/messages.hpp"

namespace adaptarm::stack {
namespace {

constexpr std::array<std::string_view, 4> kRoleNames{"plant", "controller", "supervisor", "recorder"};

// Which roles read which stack topic before the run may start (docs/topics.md). The supervisor
// has no reader of its own events; the controller and the plant never read each other's
// telemetry.
struct TopicReaders {
  std::string_view topic;
  std::vector<Role> roles;
};
const std::vector<TopicReaders>& topic_readers() {
  using transport::topics::kControllerStatus, transport::topics::kEvent, transport::topics::kJointCommand,
      transport::topics::kJointState, transport::topics::kPlantTruth;
  static const std::vector<TopicReaders> table{
      {kJointState, {Role::kController, Role::kSupervisor, Role::kRecorder}},
      {kPlantTruth, {Role::kRecorder}},
      {kJointCommand, {Role::kPlant, Role::kRecorder}},
      {kControllerStatus, {Role::kSupervisor, Role::kRecorder}},
      {kEvent, {Role::kPlant, Role::kController, Role::kRecorder}},
  };
  return table;
}

const std::vector<Role>* readers_table(std::string_view topic) {
  for (const auto& t : topic_readers()) {
    if (t.topic == topic) return &t.roles;
  }
  return nullptr;
}

}  // namespace

Roster Roster::parse(std::string_view list) {
  Roster roster;
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t comma = std::min(list.find(',', start), list.size());
    std::string_view entry = list.substr(start, comma - start);
    while (!entry.empty() && entry.front() == ' ') entry.remove_prefix(1);
    while (!entry.empty() && entry.back() == ' ') entry.remove_suffix(1);
    if (!entry.empty()) {
      Role role;
      if (!role_of_verb(entry, role)) {
        throw std::invalid_argument("roster: '" + std::string(entry) +
                                    "' is no role (expected plant, controller, supervisor, recorder)");
      }
      roster.add(role);
    }
    start = comma + 1;
  }
  return roster;
}

bool Roster::role_of_verb(std::string_view verb, Role& role) {
  if (verb == "record") verb = "recorder";
  for (std::size_t i = 0; i < kRoleNames.size(); ++i) {
    if (kRoleNames[i] == verb) {
      role = static_cast<Role>(i);
      return true;
    }
  }
  return false;
}

bool Roster::empty() const {
  for (int c : counts_) {
    if (c > 0) return false;
  }
  return true;
}

int Roster::readers_of(std::string_view topic) const {
  int n = 0;
  if (const auto* roles = readers_table(topic)) {
    for (Role r : *roles) n += count(r);
  }
  return n;
}

std::string Roster::reader_roles(std::string_view topic) const {
  std::string out;
  if (const auto* roles = readers_table(topic)) {
    for (Role r : *roles) {
      for (int i = 0; i < count(r); ++i) out += (out.empty() ? "" : ", ") + std::string(kRoleNames[static_cast<std::size_t>(r)]);
    }
  }
  return out.empty() ? "none" : out;
}

std::string Roster::to_string() const {
  std::string out;
  for (std::size_t i = 0; i < kRoleNames.size(); ++i) {
    for (int k = 0; k < counts_[i]; ++k) out += (out.empty() ? "" : ",") + std::string(kRoleNames[i]);
  }
  return out;
}

}  // namespace adaptarm::stack
