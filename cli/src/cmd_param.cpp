// adaptarm param list|get|set TARGET [NAME [VALUES…]]: live retuning over param_request /
// param_event (SPEC §5). Exit 0 accepted, 1 refused, 2 no answer in time.
#include <unistd.h>

#include <chrono>
#include <iostream>
#include <random>
#include <sstream>

#include "adaptarm/common/parameters.hpp"
#include "commands.hpp"
#include "stack_options.hpp"

namespace adaptarm::cli {
namespace {

using Clock = std::chrono::steady_clock;

/// "[30, 30] N·m·s/rad": the values and, if it has any, their units.
std::string with_units(const std::vector<double>& values, const std::string& units) {
  return common::format_values(values) + (units.empty() ? "" : " " + units);
}

/// The units of parameter `name` in the target's set ("" if none or unknown).
std::string units_of(const msg::ParamEvent& ev, const std::string& name) {
  for (const auto& p : ev.parameters) {
    if (p.name == name) return p.units;
  }
  return "";
}

std::string format_parameters(const msg::ParamEvent& ev, const std::string& only) {
  std::ostringstream os;
  for (const auto& p : ev.parameters) {
    if (!only.empty() && p.name != only) continue;
    os << "  " << p.name << " = " << with_units(p.values, p.units) << '\n';
  }
  return os.str();
}

std::uint64_t fresh_request_id() {
  std::random_device rd;
  const std::uint64_t r = (static_cast<std::uint64_t>(rd()) << 32) ^ rd() ^ static_cast<std::uint64_t>(::getpid());
  return r == 0 ? 1 : r;
}

}  // namespace

void register_param(CLI::App& app, std::function<int()>& run) {
  struct Options {
    StackOptions stack;
    std::string action, target, name;
    std::vector<double> values;
    double timeout = 10.0;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("param", "List, get or set a running process's parameters (controller, plant, supervisor)");
  cmd->add_option("action", o->action, "list | get | set")->required()->check(CLI::IsMember({"list", "get", "set"}));
  cmd->add_option("target", o->target, "Process name: controller, plant, supervisor")->required();
  cmd->add_option("name", o->name, "Parameter name (get, set)");
  cmd->add_option("values", o->values, "New values (set): one, or one per joint");
  cmd->add_option("--timeout", o->timeout, "Seconds to wait for the target's answer")->check(CLI::PositiveNumber)
      ->capture_default_str();
  o->stack.add_to(*cmd, "", StackOptions::Verb::kTool);
  cmd->callback([o, &run] {
    run = [o]() -> int {
      o->stack.start_process();
      if (o->action != "list" && o->name.empty()) throw std::invalid_argument("param " + o->action + ": NAME is required");
      if (o->action == "set" && o->values.empty()) throw std::invalid_argument("param set: VALUES are required");
      auto participant = o->stack.participant();
      const stack::StackSettings stack = o->stack.stack();
      auto events = participant->create_subscriber<msg::ParamEvent>(stack::stack_qos(transport::topics::kParamEvent, stack));
      auto requests = participant->create_publisher<msg::ParamRequest>(stack::stack_qos(transport::topics::kParamRequest, stack));
      const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o->timeout));
      // The target's current set arrives first (transient-local): it also proves the target is there.
      std::optional<msg::ParamEvent> current;
      while (!current && Clock::now() < deadline && !stack::ShutdownFlag::requested()) {
        events->wait_for_data(std::chrono::milliseconds(100));
        for (auto& ev : events->take_all()) {
          if (ev.target == o->target) current = ev;
        }
      }
      if (!current) {
        std::cerr << "adaptarm param: no answer from '" << o->target << "' within " << o->timeout
                  << " s (is it running, on this domain/prefix?)\n";
        return 2;
      }
      if (o->action == "list" || o->action == "get") {
        const std::string text = format_parameters(*current, o->action == "get" ? o->name : "");
        if (text.empty()) {
          std::cerr << "adaptarm param: '" << o->target << "' has no parameter '" << o->name << "'\n";
          return 1;
        }
        std::cout << o->target << ":\n" << text;
        return 0;
      }
      msg::ParamRequest req;
      req.request_id = fresh_request_id();
      req.target = o->target;
      req.name = o->name;
      req.values = o->values;
      auto last_send = Clock::time_point{};
      while (Clock::now() < deadline && !stack::ShutdownFlag::requested()) {
        // Re-send until answered: a request written before the target's reader matched is lost
        // (volatile); the target ignores repeats of an id it already handled.
        if (Clock::now() - last_send > std::chrono::milliseconds(500)) {
          if (auto s = requests->publish(req); !s) throw std::runtime_error(s.message());
          last_send = Clock::now();
        }
        events->wait_for_data(std::chrono::milliseconds(50));
        for (auto& ev : events->take_all()) {
          if (ev.target != o->target || ev.request_id != req.request_id) continue;
          if (ev.accepted) {
            std::cout << "accepted: " << o->target << "." << o->name << " = "
                      << with_units(o->values, units_of(ev, o->name)) << ", applied at step " << ev.applied_at_seq << '\n';
            return 0;
          }
          std::cout << "refused: " << ev.reason << '\n';
          // The reason travels as a string<256>: a long one (an unknown name lists every known
          // one) arrives cut. Say so, and where the whole of it is.
          if (ev.reason.size() >= 255) {
            std::cout << "(the reason is cut at 256 bytes on the wire; the target's log has all of it, `adaptarm param "
                         "list "
                      << o->target << "` its parameters)\n";
          }
          return 1;
        }
      }
      std::cerr << "adaptarm param: '" << o->target << "' did not answer request " << req.request_id << " within "
                << o->timeout << " s\n";
      return 2;
    };
  });
}

}  // namespace adaptarm::cli
