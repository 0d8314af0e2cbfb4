#include "bodies/body_density_share.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

#include "bodies/body_sampling.hpp"
#include "sph/kernel_pairs.hpp"

namespace buoy {

BodyDensityShare::BodyDensityShare(const BodyDef& body, float spacing, int layers,
                                   float lattice_mass, float support) {
    const BodySamples s = sample_body(body, spacing, layers, lattice_mass);
    glm::vec3 lo(0.0f), hi(0.0f);
    float farthest = 0.0f;
    for (const glm::vec3& p : s.local) {
        lo = glm::min(lo, p), hi = glm::max(hi, p);
        farthest = std::max(farthest, glm::length(p));
    }
    reach_ = farthest + support;
    origin_ = lo;
    // Cells of one support radius, or larger where a big body would need more cells than it
    // has samples (8 a sample at most): each particle still reads its 27 cells.
    const glm::vec3 extent = hi - lo;
    const double cap = 8.0 * double(std::max<size_t>(s.local.size(), 8));
    double cell = support;
    auto count = [&](double c) {
        double total = 1.0;
        for (int a = 0; a < 3; ++a) total *= 1.0 + std::floor(double(extent[a]) / c);
        return total;
    };
    while (count(cell) > cap) cell *= 1.25;
    inverse_cell_ = float(1.0 / cell);
    for (int a = 0; a < 3; ++a) cells_[a] = 1 + int(extent[a] * inverse_cell_);
    const size_t cell_count = size_t(cells_[0]) * size_t(cells_[1]) * size_t(cells_[2]);
    auto cell_of = [&](glm::vec3 p) {
        int c[3];
        for (int a = 0; a < 3; ++a)
            c[a] = std::clamp(int((p[a] - origin_[a]) * inverse_cell_), 0, cells_[a] - 1);
        return (size_t(c[0]) * size_t(cells_[1]) + size_t(c[1])) * size_t(cells_[2]) + size_t(c[2]);
    };
    // Counting sort by cell, samples in their sampling order within a cell.
    cell_start_.assign(cell_count + 1, 0);
    for (const glm::vec3& p : s.local) ++cell_start_[cell_of(p) + 1];
    for (size_t c = 0; c < cell_count; ++c) cell_start_[c + 1] += cell_start_[c];
    std::vector<uint32_t> next(cell_start_.begin(), cell_start_.end() - 1);
    const size_t n = s.local.size();
    x_.resize(n), y_.resize(n), z_.resize(n), psi_.resize(n);
    for (size_t i = 0; i < n; ++i) {
        const uint32_t k = next[cell_of(s.local[i])]++;
        x_[k] = s.local[i].x, y_[k] = s.local[i].y, z_[k] = s.local[i].z, psi_[k] = s.psi[i];
    }
}

void BodyDensityShare::add_to(const BodyState& state, const FluidParams& params,
                              FluidState& fluid) const {
    const glm::quat to_body = glm::inverse(state.orientation);
    const glm::vec3 centre = state.position;
    const float reach2 = reach_ * reach_;
    const float h2 = params.kernel.h2;
    const long n = long(fluid.size());
    with_kernel_pair(params.kernel_pair, [&](auto kernels) {
#pragma omp parallel for schedule(static)
        for (long il = 0; il < n; ++il) {
            const size_t i = size_t(il);
            const glm::vec3 d = glm::vec3(fluid.x[i], fluid.y[i], fluid.z[i]) - centre;
            if (glm::dot(d, d) > reach2) continue;
            const glm::vec3 p = to_body * d;
            int lo[3], hi[3];
            bool outside = false;
            for (int a = 0; a < 3; ++a) {
                const int c = int(std::floor((p[a] - origin_[a]) * inverse_cell_));
                lo[a] = std::max(c - 1, 0), hi[a] = std::min(c + 1, cells_[a] - 1);
                outside = outside || lo[a] > hi[a];
            }
            if (outside) continue;
            float share = 0.0f;
            for (int cx = lo[0]; cx <= hi[0]; ++cx)
                for (int cy = lo[1]; cy <= hi[1]; ++cy) {
                    const size_t row =
                        (size_t(cx) * size_t(cells_[1]) + size_t(cy)) * size_t(cells_[2]);
                    // The cells of one row are contiguous: one run of samples.
                    const uint32_t begin = cell_start_[row + size_t(lo[2])];
                    const uint32_t end = cell_start_[row + size_t(hi[2]) + 1];
                    for (uint32_t b = begin; b < end; ++b) {
                        const float rx = p.x - x_[b], ry = p.y - y_[b], rz = p.z - z_[b];
                        const float r2 = rx * rx + ry * ry + rz * rz;
                        if (r2 < h2) share += psi_[b] * kernels.density(params.kernel, r2);
                    }
                }
            fluid.density[i] += share;
        }
    });
}

}  // namespace buoy
