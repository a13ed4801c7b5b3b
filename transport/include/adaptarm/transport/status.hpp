#pragma once
// Outcome of a transport operation that can be refused at run time (bad sample, middleware error).

#include <string>
#include <utility>

namespace adaptarm::transport {

/// Success, or an error message naming what was refused and why (e.g.
/// "JointState.q: length 17 exceeds bound 16"). Construction-time mistakes (bad QoS, unknown
/// vendor) throw std::invalid_argument instead; Status is for the per-sample paths.
class [[nodiscard]] Status {
 public:
  static Status success() { return Status(); }
  static Status error(std::string message) {
    Status status;
    status.message_ = message.empty() ? std::string("unspecified error") : std::move(message);
    return status;
  }

  bool ok() const { return message_.empty(); }
  explicit operator bool() const { return ok(); }
  /// Empty on success.
  const std::string& message() const { return message_; }

 private:
  std::string message_;
};

}  // namespace adaptarm::transport
