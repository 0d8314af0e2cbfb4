#pragma once
// The kernel gradients of a step's particle pairs, gathered once for DFSPH's iterations.
//
// Between the factor alpha and the position update nothing moves, so each of the solvers'
// dozen neighbour passes would find the same pairs and evaluate the same kernel gradients
// again, over about six candidates per neighbour (27 cells of h^3 around a sphere of
// 4.19 h^3). Here the pass that computes alpha writes, per fluid particle i, its fluid
// neighbours j and m grad W_ij; the iterations read them back (a load of v_j or kappa_j
// per pair).
//
// A pair is kept as 4 floats, 16 bytes: the gradient (x, y, z) and, in the 4th, the bits of
// the neighbour's index j, so that the iterations work on one pair per 4-lane vector: the
// pair in one load and the neighbour's velocity in another (DfsphState::velocity4). Measured,
// this beats vectors of 16 pairs (whose neighbour values must be gathered lane by lane), the
// indices in an array of their own (a second load per pair), and each fluid pair kept once
// (j > i, its share scattered to both particles), which halves the bytes but is slower: the
// passes are bound by the work and latency of each pair, not by the bytes they stream
// (docs/notes/2026-12-13-performance.md). The walls and bodies need no list:
// their velocities are fixed within the step, so their share of every sum is a per-particle
// constant, sum_b psi_b grad W_ib and sum_b psi_b u_b . grad W_ib.
//
// The pairs are kept per block of kSimdBlock particles (the unit the passes share out to
// threads), each block in its own arrays, so a block is filled by one thread without any
// prefix sum over all particles and a particle's list is the same for any thread count. The
// arrays only grow: no allocation in a step once warm.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "base/padded_vector.hpp"
#include "sph/simd/particle_blocks.hpp"

namespace buoy {

struct PairGradients {
    struct Block {
        // pair p: m grad W_ij [kg/m^4] in g[4p ... 4p + 2]; g[4p + 3] holds the bits of j, the
        // neighbour's index in the sorted arrays (or the wall's, for the wall pairs)
        ParticleFloats g;
        size_t used = 0;

        int32_t neighbour(size_t p) const {
            int32_t j;
            std::memcpy(&j, &g[kGradientFloats * p + 3], sizeof j);
            return j;
        }
        const float* gradient(size_t p) const { return g.data() + kGradientFloats * p; }

        // Room for `more` pairs after the used ones, plus a vector's worth of slack that the
        // SIMD passes may load (and mask off) past a particle's last pair.
        void make_room(size_t more) {
            const size_t needed = kGradientFloats * (used + more + kSlack);
            if (needed <= g.size()) return;
            const size_t size = std::max(needed, g.size() + g.size() / 4);  // amortized
            g.reserve(size);  // reserve first: resize alone would double the capacity
            g.resize(size, 0.0f);
        }
        // Appends one pair.
        void push(int32_t neighbour, float x, float y, float z) {
            make_room(1);
            float* pair = g.data() + kGradientFloats * used;
            pair[0] = x, pair[1] = y, pair[2] = z;
            std::memcpy(&pair[3], &neighbour, sizeof neighbour);
            ++used;
        }
        static constexpr size_t kGradientFloats = 4;
        // The SIMD gathering stores a whole vector of candidates (up to 16 pairs) at a time.
        static constexpr size_t kSlack = 64;
    };
    std::vector<Block> blocks;  // block b: particles [b kSimdBlock, (b+1) kSimdBlock)
    // Particle i's pairs in its block: fluid neighbours [first[i], split[i]), then wall
    // particles (their indices into the walls' arrays) [split[i], last[i]) when the walls
    // carry their own pressure (DfsphState::walls).
    std::vector<uint32_t> first, split, last;
    ParticleFloats wall_x, wall_y, wall_z;  // sum_b psi_b grad W_ib over walls and bodies
    ParticleFloats wall_flux;               // sum_b psi_b u_b . grad W_ib (moving bodies)

    size_t size() const { return first.size(); }
    void resize(size_t n) {
        blocks.resize((n + kSimdBlock - 1) / kSimdBlock);
        first.resize(n), split.resize(n), last.resize(n);
        wall_x.resize(n), wall_y.resize(n), wall_z.resize(n), wall_flux.resize(n);
    }
    static const Block& block_of(const std::vector<Block>& blocks, size_t i) {
        return blocks[i / kSimdBlock];
    }
    // Bytes held (capacity of the pair arrays included), for reports.
    size_t bytes() const {
        size_t total = size() * (3 * sizeof(uint32_t) + 4 * sizeof(float));
        for (const Block& b : blocks) total += b.g.capacity() * sizeof(float);
        return total;
    }
    size_t pairs() const {
        size_t total = 0;
        for (const Block& b : blocks) total += b.used;
        return total;
    }
};

}  // namespace buoy
