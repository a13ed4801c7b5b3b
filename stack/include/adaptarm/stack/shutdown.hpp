#pragma once
// A process stops on SIGINT/SIGTERM: the handler only sets a flag its loops read.
#include <atomic>

namespace adaptarm::stack {

/// SIGINT/SIGTERM set this flag (the handler does nothing else). install() once per process.
class ShutdownFlag {
 public:
  static void install();
  static bool requested();
  static const std::atomic<bool>& flag();
  /// For tests and for nodes that end the run themselves.
  static void request();
};

}  // namespace adaptarm::stack
