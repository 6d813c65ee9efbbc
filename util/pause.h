#pragma once
// A request, from a signal handler, that a long run stop at its next safe point (the end of an
// update), checkpoint and exit with kExitPaused; --resume then continues it exactly. The training
// programs install the handler for SIGINT, SIGTERM and SIGUSR1 (Slurm sends one before a time
// limit, a requeue or a cancel).
#include <csignal>

namespace kerb::util {

constexpr int kExitPaused = 75;  // EX_TEMPFAIL: checkpointed but not finished

inline volatile std::sig_atomic_t& pause_flag() {
  static volatile std::sig_atomic_t flag = 0;
  return flag;
}
inline void request_pause() { pause_flag() = 1; }  // async-signal-safe
inline bool pause_requested() { return pause_flag() != 0; }

// The first SIGINT, SIGTERM or SIGUSR1 requests a pause; a second one acts as it normally would.
inline void install_pause_handlers() {
  struct sigaction sa {};
  sa.sa_handler = [](int) { request_pause(); };
  sa.sa_flags = SA_RESETHAND;
  sigemptyset(&sa.sa_mask);
  for (int sig : {SIGINT, SIGTERM, SIGUSR1}) sigaction(sig, &sa, nullptr);
}

}  // namespace kerb::util
