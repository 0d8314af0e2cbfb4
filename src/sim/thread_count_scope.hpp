#pragma once
// A world's thread count for the parallel regions started within a scope, on the calling
// thread only: OpenMP's nthreads-var belongs to the calling thread's task (OpenMP 5.2, sec.
// 2.4.2), so two worlds stepped from two threads each keep their own count, and the caller's
// count is back when the scope ends.
#include <omp.h>

namespace buoy {

class ThreadCountScope {
  public:
    // threads <= 0: the caller's count, unchanged.
    explicit ThreadCountScope(int threads) : previous_(omp_get_max_threads()) {
        if (threads > 0) omp_set_num_threads(threads);
    }
    ~ThreadCountScope() { omp_set_num_threads(previous_); }
    ThreadCountScope(const ThreadCountScope&) = delete;
    ThreadCountScope& operator=(const ThreadCountScope&) = delete;

  private:
    int previous_;
};

}  // namespace buoy
