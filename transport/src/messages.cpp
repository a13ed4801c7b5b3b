#include "adaptarm/transport/messages.hpp"

namespace adaptarm::msg {

std::string_view to_string(EventKind kind) {
  switch (kind) {
    case EventKind::kRunStart: return "run_start";
    case EventKind::kRunEnd: return "run_end";
    case EventKind::kEstop: return "estop";
    case EventKind::kEstopClear: return "estop_clear";
    case EventKind::kSafeModeEnter: return "safe_mode_enter";
    case EventKind::kSafeModeExit: return "safe_mode_exit";
    case EventKind::kDeadlineMissed: return "deadline_missed";
    case EventKind::kInvalidState: return "invalid_state";
    case EventKind::kParamChanged: return "param_changed";
    case EventKind::kError: return "error";
    case EventKind::kInfo: return "info";
  }
  return "?";
}

}  // namespace adaptarm::msg
