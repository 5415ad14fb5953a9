#include "common/stop_signal.hpp"

#include <csignal>

namespace sfrida::app {
namespace {

// The one piece of process-wide mutable state: a signal handler can only
// communicate through a lock-free object of static storage duration.
volatile std::sig_atomic_t g_stop_signal = 0;

extern "C" void record_stop_signal(int signal) { g_stop_signal = signal; }

}  // namespace

void install_stop_handlers() {
  // A fresh start: a process that runs several commands (the Python module)
  // does not see the stop of an earlier one.
  g_stop_signal = 0;
  struct sigaction action {};
  action.sa_handler = record_stop_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;  // no SA_RESTART: a blocking wait (e.g. for a sweep job) returns EINTR and looks
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

int stop_signal() { return g_stop_signal; }

std::string signal_name(int signal) {
  if (signal == SIGINT) return "SIGINT";
  if (signal == SIGTERM) return "SIGTERM";
  return "signal " + std::to_string(signal);
}

void throw_if_stopped(const std::string& where) {
  if (const int s = stop_signal(); s != 0) throw Interrupted(s, "stopped by " + signal_name(s) + " " + where);
}

}  // namespace sfrida::app
