// Impulse coupling's sums over the fluid (bodies/impulse_coupling.hpp) for a world split over
// processes, the same bits as one process's.
//
// One process sums each of the six values with deterministic_sum over its whole fluid: partial
// sums over fixed chunks of kReduceChunk indices, added in chunk order. A particle without a
// contact adds zero, which changes no sum, so the result depends only on the contacts, their
// order and the chunk each falls into: its index in the single process's arrays. Those arrays
// hold the sorted particles by cell (a cell's particles in one order on every process, all on
// the process owning the cell), then a nozzle's new particles in the order of their ids. So a
// contact's index there is the count of particles in the cells before its cell, over every
// process, plus its place in its cell; or, for a new particle, the count of sorted particles
// plus its place among the new ones.
#include <algorithm>
#include <cmath>
#include <vector>

#include "sim/fluid_exchange.hpp"
#include "sim/simulation.hpp"
#include "sph/reduce.hpp"

namespace buoy {

void Simulation::split_contact_sums(const ImpulseScratch& scratch, glm::dvec3& j_sum,
                                    glm::dvec3& l_sum) const {
    constexpr size_t kRecord = 8;  // cell, place (or id), then jx, jy, jz, lx, ly, lz
    const size_t n = fluid_.size();
    // The owned particles' sorted cells, ascending; kNotSorted (the largest key) for the new.
    const std::vector<uint32_t>& cells = last_cells_;
    const auto sorted_end =
        std::lower_bound(cells.begin(), cells.begin() + long(n), FluidExchange::kNotSorted);
    const ParticleFloats* values[6] = {&scratch.jx, &scratch.jy, &scratch.jz,
                                       &scratch.lx, &scratch.ly, &scratch.lz};
    std::vector<double> mine;
    for (size_t i = 0; i < n; ++i) {
        bool contact = false;
        for (const ParticleFloats* v : values) contact = contact || (*v)[i] != 0.0f;
        if (!contact) continue;
        const uint32_t cell = cells[i];
        mine.push_back(double(cell));
        if (cell == FluidExchange::kNotSorted)
            mine.push_back(double(fluid_.id[i] - first_new_id_));
        else
            mine.push_back(double(
                i - size_t(std::lower_bound(cells.begin(), sorted_end, cell) - cells.begin())));
        for (const ParticleFloats* v : values) mine.push_back(double((*v)[i]));
    }
    std::vector<double> all;
    exchange_->gather_all(mine, all);
    // The contacts' cells, and this process's count of sorted particles before each (and in
    // all, last), summed over the processes in their order: whole numbers, exact in doubles.
    std::vector<uint32_t> keys;
    for (size_t r = 0; r < all.size(); r += kRecord)
        if (uint32_t(all[r]) != FluidExchange::kNotSorted) keys.push_back(uint32_t(all[r]));
    std::sort(keys.begin(), keys.end());
    keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
    std::vector<double> below;
    for (const uint32_t key : keys)
        below.push_back(double(std::lower_bound(cells.begin(), sorted_end, key) - cells.begin()));
    below.push_back(double(sorted_end - cells.begin()));
    std::vector<double> every;
    exchange_->gather_all(below, every);
    std::vector<double> before(below.size(), 0.0);
    for (size_t at = 0; at < every.size(); ++at) before[at % below.size()] += every[at];
    const double sorted = before.back();
    // Each contact at its index in one process's arrays, then summed chunk by chunk.
    std::vector<std::pair<double, size_t>> order;
    for (size_t r = 0; r < all.size(); r += kRecord) {
        const uint32_t cell = uint32_t(all[r]);
        const double index =
            cell == FluidExchange::kNotSorted
                ? sorted + all[r + 1]
                : before[size_t(std::lower_bound(keys.begin(), keys.end(), cell) - keys.begin())] +
                      all[r + 1];
        order.emplace_back(index, r);
    }
    std::sort(order.begin(), order.end());
    double total[6] = {0, 0, 0, 0, 0, 0}, chunk_sum[6] = {0, 0, 0, 0, 0, 0};
    double chunk = -1.0;
    for (const auto& [index, r] : order) {
        const double c = std::floor(index / double(kReduceChunk));
        if (c != chunk) {
            for (int k = 0; k < 6; ++k) total[k] += chunk_sum[k], chunk_sum[k] = 0.0;
            chunk = c;
        }
        for (int k = 0; k < 6; ++k) chunk_sum[k] += all[r + 2 + size_t(k)];
    }
    for (int k = 0; k < 6; ++k) total[k] += chunk_sum[k];
    j_sum = {total[0], total[1], total[2]};
    l_sum = {total[3], total[4], total[5]};
}

}  // namespace buoy
