#pragma once
// The parts' regions: Zoltan's recursive coordinate bisection (RCB; Berger & Bokhari 1987) of
// the occupied grid cells, each weighted by its particle count. Every part's region is then a
// box, and a cell belongs to the part whose box holds the cell's point (the lower faces in,
// the upper out, so that boxes sharing a face never both hold it). A cell's point is its
// centre moved by a fixed pseudo-random fraction of the cell along each axis: the centres of a
// plane of cells share a coordinate, and a cut through them would split them between parts in
// a way no box can tell. The cells, not the
// particles, are split, so that each cell's particles all live on one process and keep the
// order a single process gives them.
#include <vector>

#include <mpi.h>
#include <glm/vec3.hpp>

#include "base/padded_vector.hpp"
#include "sph/grid.hpp"

struct Zoltan_Struct;

namespace buoy {

struct PartBox {
    glm::dvec3 lo, hi;
};

class CellPartition {
  public:
    explicit CellPartition(MPI_Comm comm);
    ~CellPartition();
    CellPartition(const CellPartition&) = delete;
    CellPartition& operator=(const CellPartition&) = delete;

    // New regions from the cells this process holds (`keys`, each once) and their particle
    // counts; every process calls it together. Throws std::runtime_error when Zoltan fails.
    void balance(const GridGeometry& grid, const std::vector<uint32_t>& keys,
                 const ParticleFloats& counts);

    // The part that owns a cell (its key).
    int owner(const GridGeometry& grid, uint32_t cell) const;
    // Whether a cell's point lies within `reach` (per axis) of part's box.
    bool within_reach(const GridGeometry& grid, int part, uint32_t cell, glm::dvec3 reach) const;
    // The cell's owner first, then every other part within `reach` of it, into `parts`.
    void destinations(const GridGeometry& grid, uint32_t cell, glm::dvec3 reach,
                      std::vector<int>& parts) const;
    const std::vector<PartBox>& boxes() const { return boxes_; }

    // How far a cell's point lies from its centre, at most, along each axis: this fraction of
    // the cell's size.
    static constexpr double kJitter = 0.4;
    static constexpr double kJitterReach = 0.5 * kJitter;
    static glm::dvec3 cell_point(const GridGeometry& grid, uint32_t key);

  private:
    MPI_Comm comm_;
    Zoltan_Struct* zoltan_ = nullptr;
    std::vector<PartBox> boxes_;
    // What Zoltan's query functions read during balance().
    const GridGeometry* grid_ = nullptr;
    const std::vector<uint32_t>* keys_ = nullptr;
    const ParticleFloats* counts_ = nullptr;
    friend struct ZoltanQueries;
};

}  // namespace buoy
