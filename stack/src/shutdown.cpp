#include "adaptarm/stack/shutdown.hpp"

#include <csignal>

namespace adaptarm::stack {
namespace {

std::atomic<bool> g_shutdown{false};

extern "C" void on_signal(int) { g_shutdown.store(true); }

}  // namespace

void ShutdownFlag::install() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}
bool ShutdownFlag::requested() { return g_shutdown.load(); }
const std::atomic<bool>& ShutdownFlag::flag() { return g_shutdown; }
void ShutdownFlag::request() { g_shutdown.store(true); }

}  // namespace adaptarm::stack
