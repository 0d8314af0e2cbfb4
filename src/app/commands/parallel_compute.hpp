#pragma once
// A check of the machine under a benchmark: how much arithmetic several threads get done at
// once, against one thread alone. The project's 2-vCPU VMs sometimes run their two vCPUs on
// one physical core (SMT siblings): integer code then runs at full speed on both, but the
// floating-point units are shared, and two threads of the SPH sums do little more than one.
// The host moves the vCPUs within minutes, so `buoy bench` checks before and after its
// repeats and reports both, beside the speed-up it measured.

namespace buoy {

// threads x (the time one thread alone takes for a fixed amount of vector multiply-adds) /
// (the time `threads` threads take when each does that amount at once), the fastest of five
// trials of each, taking turns: about `threads` where every thread has a core of its own,
// about 1 where they share one core's floating-point units. The threads are new ones (not
// OpenMP's pool), thread t pinned to the t-th CPU the process may run on (cycling), so that
// the check sees those CPUs rather than where the scheduler first put its threads. Takes about 0.1
// s (each thread does less where there are more threads than CPUs); threads below 1 count as 1. -1
// where the system would not start that many threads.
double parallel_compute_ratio(int threads);

}  // namespace buoy
