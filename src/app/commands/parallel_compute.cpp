// parallel_compute_ratio: chains of multiply-adds in the widest vectors the CPU has (Highway,
// dynamic dispatch: foreach_target.h compiles this file once per target), timed on one thread
// and on several at once.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "app/commands/parallel_compute.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <system_error>
#include <thread>
#include <vector>

#include "app/commands/cpu_affinity.hpp"
#include "app/commands/parallel_compute.hpp"

HWY_BEFORE_NAMESPACE();
namespace buoy {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// `iterations` rounds of 12 independent vector multiply-adds: more chains than the latency
// of one times the units that issue them, so one thread alone keeps every floating-point
// unit busy, and a second thread on the same core can only take turns with it. The result
// (which nothing reads but the caller's sink) keeps the compiler from dropping the loop.
float MultiplyAddChains(int64_t iterations) {
    const hn::ScalableTag<float> d;
    using V = hn::Vec<decltype(d)>;
    constexpr int kChains = 12;
    V a[kChains];
    for (int c = 0; c < kChains; ++c) a[c] = hn::Set(d, 1.0f + 1e-7f * float(c));
    const V m = hn::Set(d, 0.9999999f), add = hn::Set(d, 1e-7f);
    for (int64_t i = 0; i < iterations; ++i)
        for (int c = 0; c < kChains; ++c) a[c] = hn::MulAdd(a[c], m, add);
    V sum = a[0];
    for (int c = 1; c < kChains; ++c) sum = hn::Add(sum, a[c]);
    return hn::GetLane(hn::SumOfLanes(d, sum));
}

}  // namespace HWY_NAMESPACE
}  // namespace buoy
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace buoy {
HWY_EXPORT(MultiplyAddChains);

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Wall seconds for `threads` new threads to run `iterations` each, counted from the moment
// all of them have started (thread creation is not the arithmetic being measured); -1 when
// the system would not start them all (those started are released and joined first).
double time_together(int threads, int64_t iterations, const std::vector<int>& cpus) {
    std::atomic<int> ready{0};
    std::atomic<bool> go{false}, cancelled{false};
    std::vector<float> sinks(size_t(threads), 0.0f);
    std::vector<std::thread> pool;
    try {
        for (int t = 0; t < threads; ++t) {
            pool.emplace_back([&, t] {
                ready.fetch_add(1);
                while (!go.load(std::memory_order_acquire)) std::this_thread::yield();
                if (!cancelled.load())
                    sinks[size_t(t)] = HWY_DYNAMIC_DISPATCH(MultiplyAddChains)(iterations);
            });
            pin_to(pool.back(), cpus, size_t(t));  // thread t on the t-th CPU allowed
        }
    } catch (const std::system_error&) {
        cancelled.store(true);
        go.store(true, std::memory_order_release);
        for (std::thread& th : pool) th.join();
        return -1.0;
    }
    while (ready.load() < threads) std::this_thread::yield();
    const Clock::time_point t0 = Clock::now();
    go.store(true, std::memory_order_release);
    for (std::thread& th : pool) th.join();
    const double seconds = seconds_since(t0);
    volatile float sink = 0.0f;
    for (float s : sinks) sink = sink + s;
    return seconds;
}

}  // namespace

double parallel_compute_ratio(int threads) {
    threads = std::max(threads, 1);
    // About 10 ms of one thread's work (calibrated on a short run of the same loop), less
    // where there are more threads than CPUs, so that a trial of them all stays that short.
    const int64_t probe = int64_t(1) << 14;
    const std::vector<int> cpus = allowed_cpus();
    const double probe_seconds = time_together(1, probe, cpus);
    if (probe_seconds < 0.0) return -1.0;
    const double usable = double(std::max<size_t>(1, cpus.size()));
    const double share = std::min(1.0, usable / double(threads));
    const int64_t iterations = std::max<int64_t>(
        probe, int64_t(double(probe) * 0.01 * share / std::max(probe_seconds, 1e-6)));
    // The fastest of five trials of each, taking turns: another process that takes a CPU
    // now and then (ctest runs two tests at once) slows some trials, and seldom all five.
    double t1 = 1e30, tn = 1e30;
    for (int trial = 0; trial < 5; ++trial) {
        const double alone = time_together(1, iterations, cpus);
        const double together = time_together(threads, iterations, cpus);
        if (alone < 0.0 || together < 0.0) return -1.0;
        t1 = std::min(t1, alone), tn = std::min(tn, together);
    }
    return double(threads) * t1 / tn;
}

}  // namespace buoy
#endif  // HWY_ONCE
