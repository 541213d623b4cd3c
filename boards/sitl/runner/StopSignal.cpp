#include "StopSignal.hpp"

#include <signal.h>

namespace fullact::sitl {

namespace {

// Signal handlers can reach nothing but globals; lock-free atomics are safe to touch from them.
std::atomic<bool> g_stop{false};
std::atomic<int> g_signal{0};
static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<int>::is_always_lock_free,
              "a signal handler may only touch lock-free atomics");

extern "C" void onStopSignal(int signo) {
  g_signal.store(signo);
  g_stop.store(true);
}

}  // namespace

const std::atomic<bool>& installStopSignals() {
  static const bool installed = [] {
    struct sigaction sa {};
    sa.sa_handler = onStopSignal;
    sa.sa_flags = SA_RESETHAND;  // the next signal takes the default action: the process ends
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
    return true;
  }();
  (void)installed;
  return g_stop;
}

int stopSignal() { return g_signal.load(); }

}  // namespace fullact::sitl
