#pragma once
// The run statistics' stage timings (StageSeconds): a stage of the step runs inside timed(),
// which adds its wall-clock seconds to that stage's total, so the step reads as its stages.
#include <chrono>
#include <utility>

namespace buoy {

// Runs stage() and adds the seconds it took to `total`; returns what stage() returns.
template <class Stage>
decltype(auto) timed(double& total, Stage&& stage) {
    struct AddOnExit {
        double& total;
        std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
        ~AddOnExit() {
            total +=
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        }
    } add{total};
    return std::forward<Stage>(stage)();
}

}  // namespace buoy
