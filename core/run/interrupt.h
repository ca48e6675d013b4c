// SIGINT (Ctrl-C) and SIGTERM end a run cleanly: the handler only sets a flag,
// the run driver polls it once per step, finishes that step, writes the
// outputs of its state and a state file, and the program exits 130 or 143
// (128 + the signal, as a shell reports a process the signal ended).
#pragma once

#include <stdexcept>
#include <string>

namespace caldem {

// Installs the handlers (once; later calls do nothing). A second signal while
// the outputs are written ends the program at once, as without handlers.
void catch_interrupts();
// The signal that asked the run to stop, or 0.
int interrupt_requested();
// Forgets a request (tests; a GUI that runs again).
void clear_interrupt();
// For tests: as if the signal had come.
void request_interrupt(int signal_number);

// Thrown by the run driver after it wrote the outputs of the interrupted run.
struct Interrupted : std::runtime_error {
  explicit Interrupted(int signal_number);
  int signal_number;
  int exit_code() const { return 128 + signal_number; }
};

}  // namespace caldem
