#pragma once
// Progress of a long run on stderr: a redrawn bar on a terminal, plain lines at every 10 %
// otherwise (logs, CI), nothing with --quiet. It counts simulated seconds (buoy run) or steps
// (buoy bench), for the command and the Python module alike.
#include <chrono>
#include <string>

namespace buoy {

class Progress {
  public:
    enum class Style { Bar, Lines, Quiet };
    enum class Unit { SimulatedSeconds, Steps };
    static Style detect(bool quiet);

    // `total`: of the unit counted.
    Progress(Style style, double total, Unit unit = Unit::SimulatedSeconds);
    // `done`: simulated seconds or steps so far, as counted; `steps` all steps so far.
    void update(double done, long steps, size_t particles);
    void finish(double done, long steps, size_t particles);

  private:
    std::string line(double done, long steps, size_t particles, bool bar) const;
    double elapsed() const;

    Style style_;
    double total_;
    Unit unit_;
    std::chrono::steady_clock::time_point start_;
    double last_draw_ = -1.0;
    int next_decile_ = 1;
};

}  // namespace buoy
