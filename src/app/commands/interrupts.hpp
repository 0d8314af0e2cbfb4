#pragma once
// Ctrl-C and SIGTERM for `buoy run`: SIGINT counts once (the run finishes its frame), a second
// one stops it at once; SIGTERM (kill, timeout, a batch system's end of time, mpirun passing
// on a Ctrl-C) counts as both: a frame can take minutes, and whoever sends it will not wait
// that long before SIGKILL.
#include <atomic>

namespace buoy {

// Sets the count to 0 and installs the handler for SIGINT and SIGTERM.
void install_interrupt_handler();
// The signals counted since (1: finish the frame; 2 or more: stop now).
int interrupts();

}  // namespace buoy
