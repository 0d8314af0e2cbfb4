#include "io/probe_means.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "base/state_stream.hpp"

namespace buoy {

long ProbeMeans::interval_of(double t) const {
    // The tolerance keeps a step that ends on k / fps in interval k despite the clock's
    // rounding.
    return long(std::ceil(t * fps_ - 1e-6));
}

void ProbeMeans::write_row(double time, CsvWriter& out) {
    std::vector<double> mean(sum_.size());
    for (size_t p = 0; p < sum_.size(); ++p)
        mean[p] = count_ > 0 ? sum_[p] / double(count_) : last_[p];
    out.row(time, mean);
    std::fill(sum_.begin(), sum_.end(), 0.0);
    count_ = 0;
}

void ProbeMeans::add(double t, const std::vector<double>& values, CsvWriter& out) {
    const long k = std::max(0L, interval_of(t));
    while (interval_ < k) {
        write_row(double(interval_) / fps_, out);
        ++interval_;
    }
    for (size_t p = 0; p < values.size(); ++p) sum_[p] += values[p];
    last_ = values;
    ++count_;
}

void ProbeMeans::finish(double t, const std::vector<double>& values, CsvWriter& out) {
    add(t, values, out);
    write_row(t, out);
}

std::string ProbeMeans::save() const {
    StateWriter w;
    w.value(int64_t(interval_)), w.value(int64_t(count_));
    w.array(sum_), w.array(last_);
    return w.bytes();
}

void ProbeMeans::restore(std::string_view bytes) {
    StateReader r(bytes);
    int64_t interval = 0, count = 0;
    std::vector<double> sum, last;
    r.value(interval), r.value(count);
    r.array(sum), r.array(last);
    if (!r.at_end() || sum.size() != sum_.size() || last.size() != last_.size() || count < 0)
        throw std::runtime_error("its probe means do not match the scene's probes");
    interval_ = long(interval), count_ = long(count), sum_ = sum, last_ = last;
}

}  // namespace buoy
