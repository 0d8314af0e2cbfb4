#include "io/progress.hpp"

#include <algorithm>
#include <cstdio>

#include <unistd.h>

namespace buoy {

Progress::Style Progress::detect(bool quiet) {
    if (quiet) return Style::Quiet;
    return isatty(STDERR_FILENO) ? Style::Bar : Style::Lines;
}

Progress::Progress(Style style, double total, Unit unit)
    : style_(style), total_(total), unit_(unit), start_(std::chrono::steady_clock::now()) {}

double Progress::elapsed() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

std::string Progress::line(double done, long steps, size_t particles, bool bar) const {
    const double wall = elapsed();
    const double fraction = total_ > 0.0 ? std::clamp(done / total_, 0.0, 1.0) : 1.0;
    const double rate = wall > 0.0 ? double(steps) / wall : 0.0;
    const double eta = fraction > 0.0 ? wall * (1.0 - fraction) / fraction : 0.0;
    char buf[256];
    std::string b;
    if (bar) {
        const int width = 24, filled = int(fraction * width + 0.5);
        // Appended piecewise: GCC 12 warns falsely on "literal" + std::string (PR105651).
        b.reserve(size_t(width) + 3);
        b.push_back('[');
        b.append(size_t(filled), '#').append(size_t(width - filled), ' ').append("] ");
    }
    if (unit_ == Unit::Steps)
        std::snprintf(buf, sizeof buf,
                      "%s%3.0f%%  %ld/%.0f steps  %.0f steps/s  %zu particles  ETA %.0f s",
                      b.c_str(), fraction * 100.0, steps, total_, rate, particles, eta);
    else
        std::snprintf(
            buf, sizeof buf,
            "%s%3.0f%%  t %.3f/%.3f s  %ld steps  %.0f steps/s  %zu particles  ETA %.0f s",
            b.c_str(), fraction * 100.0, done, total_, steps, rate, particles, eta);
    return buf;
}

void Progress::update(double done, long steps, size_t particles) {
    if (style_ == Style::Quiet) return;
    if (style_ == Style::Bar) {
        const double now = elapsed();
        if (now - last_draw_ < 0.1) return;
        last_draw_ = now;
        std::fprintf(stderr, "\r%s\033[K", line(done, steps, particles, true).c_str());
        std::fflush(stderr);
        return;
    }
    const double fraction = total_ > 0.0 ? done / total_ : 1.0;
    if (fraction * 10.0 + 1e-9 >= next_decile_ && next_decile_ <= 10) {
        while (fraction * 10.0 + 1e-9 >= next_decile_) ++next_decile_;
        std::fprintf(stderr, "buoy: %s\n", line(done, steps, particles, false).c_str());
        std::fflush(stderr);
    }
}

void Progress::finish(double done, long steps, size_t particles) {
    if (style_ == Style::Bar) {
        std::fprintf(stderr, "\r%s\033[K\n", line(done, steps, particles, true).c_str());
    }
}

}  // namespace buoy
