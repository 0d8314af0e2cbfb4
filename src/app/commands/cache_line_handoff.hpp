#pragma once
// A second check of the machine under a benchmark: how long a cache line that one thread
// writes takes to reach another. Two threads of the SPH step hand each other the particles at
// the edge of their shares, the sums' cursors and the barriers' flags, so the step's 2-thread
// speed-up falls as this time grows. A VM's host places its vCPUs and may move them, so the
// time changes from one spell to the next (docs/notes/2026-12-22-performance.md has the
// measurements).

namespace buoy {

// Nanoseconds for one hand-over of a cache line between two new threads (not OpenMP's pool)
// that take turns writing one atomic: half the fastest round trip time of five trials of a few
// thousand round trips (about 2 ms each, at most 20 ms). Where the two threads share a CPU
// each hand-over waits for the scheduler (microseconds). -1 where the system would not start
// a second thread.
double cache_line_handoff_ns();

}  // namespace buoy
