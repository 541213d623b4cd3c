// A request to stop a run from outside: SIGINT (Ctrl-C) or SIGTERM. The handler only records the
// signal; the front end's loop polls stopRequested() each step and ends the run the clean way
// (RunWriter::finish, the summary's outcome "interrupted"), so an interrupted run leaves complete
// files. A second signal while the first is pending takes the default action (the process ends at
// once: a way out of a loop that no longer polls).
#pragma once

#include <atomic>

namespace fullact::sitl {

// Installs the handlers for SIGINT and SIGTERM (once; later calls do nothing) and returns the flag
// they set.
const std::atomic<bool>& installStopSignals();

// The signal that set the flag (0: none).
int stopSignal();

}  // namespace fullact::sitl
