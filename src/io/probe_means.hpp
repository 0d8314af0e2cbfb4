#pragma once
// probes.csv at output.probe_fps: rows far more often than frames, so that a pressure peak
// between two frames is not missed. Each row, at t = k / probe_fps, is the mean of the probe
// values taken at the start of every step within ((k - 1) / probe_fps, k / probe_fps] (the
// row at t = 0: the initial state); an interval in which no step starts (steps longer than it)
// repeats the latest value taken.
#include <string>
#include <string_view>
#include <vector>

#include "io/csv_writer.hpp"

namespace buoy {

class ProbeMeans {
  public:
    ProbeMeans(double probe_fps, size_t probes) : fps_(probe_fps), sum_(probes), last_(probes) {}

    // Values taken at time t (after those of earlier times): the rows of the intervals before
    // t's are complete, and written.
    void add(double t, const std::vector<double>& values, CsvWriter& out);
    // The run's end at t, with the values there: the row of t's interval, at t.
    void finish(double t, const std::vector<double>& values, CsvWriter& out);

    // What a checkpoint keeps: the open interval's sums, and the latest values.
    std::string save() const;
    // Throws std::runtime_error on bytes save() did not write for this many probes.
    void restore(std::string_view bytes);

  private:
    long interval_of(double t) const;
    void write_row(double time, CsvWriter& out);

    double fps_;
    long interval_ = 0;  // k of the open interval
    long count_ = 0;     // values taken in it
    std::vector<double> sum_, last_;
};

}  // namespace buoy
