#include "adaptarm/bridge/parameter_bridge.hpp"

#include <algorithm>
#include <sstream>

namespace adaptarm::bridge {

std::optional<std::pair<std::string, std::string>> split_parameter_name(const std::string& full_name) {
  const auto dot = full_name.find('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == full_name.size()) return std::nullopt;
  return std::make_pair(full_name.substr(0, dot), full_name.substr(dot + 1));
}

ParameterBridge::ParameterBridge(ParameterBridgeOptions options)
    : options_(options), next_request_id_(options.first_request_id == 0 ? 1 : options.first_request_id) {}

std::vector<Parameter> ParameterBridge::all() const {
  std::vector<Parameter> out;
  for (const auto& [target, set] : sets_) {
    for (const msg::Parameter& p : set) out.push_back({target + "." + p.name, p.values, p.units});
  }
  std::sort(out.begin(), out.end(), [](const Parameter& a, const Parameter& b) { return a.name < b.name; });
  return out;
}

std::optional<Parameter> ParameterBridge::current(const std::string& full_name) const {
  const auto parts = split_parameter_name(full_name);
  if (!parts) return std::nullopt;
  const auto set = sets_.find(parts->first);
  if (set == sets_.end()) return std::nullopt;
  for (const msg::Parameter& p : set->second) {
    if (p.name == parts->second) return Parameter{full_name, p.values, p.units};
  }
  return std::nullopt;
}

void ParameterBridge::on_get(ClientId client, const GetParameters& get, ParameterOutput& out) const {
  std::vector<Parameter> values;
  if (get.names.empty()) {
    values = all();
  } else {
    for (const std::string& name : get.names) {
      if (auto p = current(name)) values.push_back(*p);
    }
  }
  out.messages.push_back({client, parameter_values_json(values, get.id)});
}

void ParameterBridge::on_set(ClientId client, const SetParameters& set, double now_s, ParameterOutput& out) {
  const std::uint64_t group_id = next_group_++;
  Group& group = groups_[group_id];
  group.client = client;
  group.reply_id = set.id;
  for (const SetParameters::Item& item : set.parameters) {
    group.names.push_back(item.name);
    std::string refusal = item.error;
    const auto parts = split_parameter_name(item.name);
    if (refusal.empty() && !parts) {
      refusal = "'" + item.name + "': parameter names are <target>.<name>, e.g. controller.K";
    }
    if (refusal.empty() && item.values.size() > msg::kMaxJoints) {
      refusal = item.name + ": " + std::to_string(item.values.size()) + " values, at most " +
                std::to_string(msg::kMaxJoints);
    }
    if (!refusal.empty()) {
      out.messages.push_back({client, status_json(StatusLevel::kError, "refused: " + refusal)});
      continue;
    }
    msg::ParamRequest request;
    request.request_id = next_request_id_++;
    request.target = parts->first;
    request.name = parts->second;
    request.values = item.values;
    out.requests.push_back(request);
    pending_[request.request_id] = Pending{request, group_id, now_s, now_s};
    ++group.open;
  }
  if (group.open == 0) close_request(group_id, out);
}

void ParameterBridge::close_request(std::uint64_t group_id, ParameterOutput& out) {
  const auto it = groups_.find(group_id);
  if (it == groups_.end()) return;
  const Group& group = it->second;
  if (group.reply_id) {
    std::vector<Parameter> values;
    for (const std::string& name : group.names) {
      if (auto p = current(name)) values.push_back(*p);
    }
    out.messages.push_back({group.client, parameter_values_json(values, group.reply_id)});
  }
  groups_.erase(it);
}

void ParameterBridge::subscribe(ClientId client, const std::vector<std::string>& names) {
  auto& subscribed = subscriptions_[client];
  subscribed.insert(names.begin(), names.end());
}

void ParameterBridge::unsubscribe(ClientId client, const std::vector<std::string>& names) {
  auto it = subscriptions_.find(client);
  if (it == subscriptions_.end()) return;
  for (const std::string& n : names) it->second.erase(n);
}

void ParameterBridge::remove_client(ClientId client) {
  subscriptions_.erase(client);
  for (auto& [id, group] : groups_) {
    if (group.client == client) group.reply_id.reset();  // nobody to answer; requests still complete
  }
}

void ParameterBridge::on_event(const msg::ParamEvent& event, double /*now_s*/, ParameterOutput& out) {
  // What changed for subscribers: values that differ from (or are new to) the last set.
  std::vector<Parameter> changed;
  const auto previous = sets_.find(event.target);
  for (const msg::Parameter& p : event.parameters) {
    bool same = false;
    if (previous != sets_.end()) {
      for (const msg::Parameter& old : previous->second) {
        if (old.name == p.name) same = old.values == p.values;
      }
    }
    if (!same) changed.push_back({event.target + "." + p.name, p.values, p.units});
  }
  sets_[event.target] = event.parameters;
  for (const auto& [client, names] : subscriptions_) {
    std::vector<Parameter> theirs;
    for (const Parameter& p : changed) {
      if (names.count(p.name) != 0) theirs.push_back(p);
    }
    if (!theirs.empty()) out.messages.push_back({client, parameter_values_json(theirs, std::nullopt)});
  }

  const auto pending = pending_.find(event.request_id);
  if (event.request_id == 0 || pending == pending_.end() || pending->second.request.target != event.target) return;
  const std::uint64_t group_id = pending->second.group;
  pending_.erase(pending);
  auto group = groups_.find(group_id);
  if (group == groups_.end()) return;
  if (!event.accepted) {
    out.messages.push_back({group->second.client, status_json(StatusLevel::kError, "refused: " + event.reason)});
  } else {
    // What `adaptarm param set` prints: the value as the target now holds it and the step it took
    // effect at (the protocol's reply carries the value only).
    const std::string name = event.target + "." + event.name;
    std::ostringstream text;
    text << "accepted: " << name << " = ";
    if (const auto now = current(name)) {
      text << "[";
      for (std::size_t i = 0; i < now->values.size(); ++i) text << (i ? ", " : "") << now->values[i];
      text << "]" << (now->units.empty() ? "" : " " + now->units);
    }
    text << ", applied at step " << event.applied_at_seq;
    out.messages.push_back({group->second.client, status_json(StatusLevel::kInfo, text.str())});
  }
  if (--group->second.open == 0) close_request(group_id, out);
}

void ParameterBridge::tick(double now_s, ParameterOutput& out) {
  std::vector<std::uint64_t> expired;
  for (auto& [id, p] : pending_) {
    if (now_s - p.first_sent_s >= options_.timeout_s) {
      expired.push_back(id);
    } else if (now_s - p.sent_s >= options_.resend_s) {
      out.requests.push_back(p.request);  // the target ignores an id it already handled
      p.sent_s = now_s;
    }
  }
  for (std::uint64_t id : expired) {
    const Pending p = pending_.at(id);
    pending_.erase(id);
    auto group = groups_.find(p.group);
    if (group == groups_.end()) continue;
    std::ostringstream why;
    why << p.request.target << "." << p.request.name << ": no answer from '" << p.request.target << "' within "
        << options_.timeout_s << " s (is it running, on this domain/prefix?)";
    out.messages.push_back({group->second.client, status_json(StatusLevel::kError, why.str())});
    if (--group->second.open == 0) close_request(p.group, out);
  }
}

}  // namespace adaptarm::bridge
