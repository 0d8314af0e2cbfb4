#include "parallel/cell_partition.hpp"

#include <cfloat>
#include <limits>
#include <stdexcept>
#include <string>

#include <zoltan.h>

namespace buoy {
namespace {

// A fraction in [0, 1) from a cell's key and an axis (splitmix64's finaliser).
double jitter(uint32_t key, int axis) {
    uint64_t z = uint64_t(key) * 3 + uint64_t(axis) + 0x9E3779B97F4A7C15ull;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return double((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
}

}  // namespace

glm::dvec3 CellPartition::cell_point(const GridGeometry& g, uint32_t key) {
    const uint32_t k = key % uint32_t(g.nz), j = key / uint32_t(g.nz) % uint32_t(g.ny),
                   i = key / uint32_t(g.nz) / uint32_t(g.ny);
    const glm::dvec3 size(g.cell, g.cell, g.cell_z());
    glm::dvec3 p;
    for (int a = 0; a < 3; ++a) {
        const double index = a == 0 ? double(i) : a == 1 ? double(j) : double(k);
        p[a] = double(g.origin[a]) + (index + 0.5 + kJitter * (jitter(key, a) - 0.5)) * size[a];
    }
    return p;
}

namespace {}  // namespace

// Zoltan's callbacks over the cells given to balance().
struct ZoltanQueries {
    static int count(void* data, int* ierr) {
        *ierr = ZOLTAN_OK;
        return int(static_cast<CellPartition*>(data)->keys_->size());
    }
    static void list(void* data, int, int, ZOLTAN_ID_PTR gids, ZOLTAN_ID_PTR lids, int,
                     float* weights, int* ierr) {
        const auto* p = static_cast<CellPartition*>(data);
        for (size_t c = 0; c < p->keys_->size(); ++c) {
            gids[c] = (*p->keys_)[c];
            lids[c] = ZOLTAN_ID_TYPE(c);
            weights[c] = (*p->counts_)[c];
        }
        *ierr = ZOLTAN_OK;
    }
    static int dimensions(void*, int* ierr) {
        *ierr = ZOLTAN_OK;
        return 3;
    }
    static void centres(void* data, int, int, int n, ZOLTAN_ID_PTR gids, ZOLTAN_ID_PTR, int,
                        double* xyz, int* ierr) {
        const auto* p = static_cast<CellPartition*>(data);
        for (int c = 0; c < n; ++c) {
            const glm::dvec3 centre = CellPartition::cell_point(*p->grid_, uint32_t(gids[c]));
            xyz[3 * c] = centre.x, xyz[3 * c + 1] = centre.y, xyz[3 * c + 2] = centre.z;
        }
        *ierr = ZOLTAN_OK;
    }
};

CellPartition::CellPartition(MPI_Comm comm) : comm_(comm) {
    float version = 0.0f;
    if (Zoltan_Initialize(0, nullptr, &version) != ZOLTAN_OK)
        throw std::runtime_error("Zoltan_Initialize failed");
    zoltan_ = Zoltan_Create(comm);
    if (!zoltan_) throw std::runtime_error("Zoltan_Create failed");
    Zoltan_Set_Param(zoltan_, "DEBUG_LEVEL", "0");
    Zoltan_Set_Param(zoltan_, "LB_METHOD", "RCB");
    Zoltan_Set_Param(zoltan_, "NUM_GID_ENTRIES", "1");
    Zoltan_Set_Param(zoltan_, "NUM_LID_ENTRIES", "1");
    Zoltan_Set_Param(zoltan_, "OBJ_WEIGHT_DIM", "1");
    Zoltan_Set_Param(zoltan_, "RETURN_LISTS", "NONE");
    Zoltan_Set_Param(zoltan_, "KEEP_CUTS", "1");  // for Zoltan_RCB_Box
    // Tighter than the rebalancing threshold (ExchangeOptions), so that a new partition has room
    // to drift before the next.
    Zoltan_Set_Param(zoltan_, "IMBALANCE_TOL", "1.02");
    Zoltan_Set_Num_Obj_Fn(zoltan_, &ZoltanQueries::count, this);
    Zoltan_Set_Obj_List_Fn(zoltan_, &ZoltanQueries::list, this);
    Zoltan_Set_Num_Geom_Fn(zoltan_, &ZoltanQueries::dimensions, this);
    Zoltan_Set_Geom_Multi_Fn(zoltan_, &ZoltanQueries::centres, this);
}

CellPartition::~CellPartition() {
    Zoltan_Destroy(&zoltan_);
}

void CellPartition::balance(const GridGeometry& grid, const std::vector<uint32_t>& keys,
                            const ParticleFloats& counts) {
    grid_ = &grid, keys_ = &keys, counts_ = &counts;
    int changes = 0, gid_entries = 0, lid_entries = 0, imports = 0, exports = 0;
    ZOLTAN_ID_PTR import_gids = nullptr, import_lids = nullptr, export_gids = nullptr,
                  export_lids = nullptr;
    int *import_procs = nullptr, *import_parts = nullptr, *export_procs = nullptr,
        *export_parts = nullptr;
    const int status =
        Zoltan_LB_Partition(zoltan_, &changes, &gid_entries, &lid_entries, &imports, &import_gids,
                            &import_lids, &import_procs, &import_parts, &exports, &export_gids,
                            &export_lids, &export_procs, &export_parts);
    Zoltan_LB_Free_Part(&import_gids, &import_lids, &import_procs, &import_parts);
    Zoltan_LB_Free_Part(&export_gids, &export_lids, &export_procs, &export_parts);
    grid_ = nullptr, keys_ = nullptr, counts_ = nullptr;
    if (status != ZOLTAN_OK)
        throw std::runtime_error("Zoltan's RCB partition failed (code " + std::to_string(status) +
                                 ")");
    int parts = 0;
    MPI_Comm_size(comm_, &parts);
    boxes_.assign(size_t(parts), PartBox{});
    for (int p = 0; p < parts; ++p) {
        int dims = 0;
        PartBox& b = boxes_[size_t(p)];
        if (Zoltan_RCB_Box(zoltan_, p, &dims, &b.lo.x, &b.lo.y, &b.lo.z, &b.hi.x, &b.hi.y,
                           &b.hi.z) != ZOLTAN_OK)
            throw std::runtime_error("Zoltan_RCB_Box failed for part " + std::to_string(p));
    }
    // One part: no cut, all of space (Zoltan leaves the box of a single part unset).
    if (parts == 1) {
        const double inf = std::numeric_limits<double>::infinity();
        boxes_[0] = PartBox{glm::dvec3(-inf), glm::dvec3(inf)};
    }
}

int CellPartition::owner(const GridGeometry& grid, uint32_t cell) const {
    const glm::dvec3 c = cell_point(grid, cell);
    for (size_t p = 0; p < boxes_.size(); ++p) {
        const PartBox& b = boxes_[p];
        if (c.x >= b.lo.x && c.x < b.hi.x && c.y >= b.lo.y && c.y < b.hi.y && c.z >= b.lo.z &&
            c.z < b.hi.z)
            return int(p);
    }
    return 0;  // (the boxes tile space: not reached)
}

bool CellPartition::within_reach(const GridGeometry& grid, int part, uint32_t cell,
                                 glm::dvec3 reach) const {
    const PartBox& b = boxes_[size_t(part)];
    const glm::dvec3 c = cell_point(grid, cell);
    return c.x >= b.lo.x - reach.x && c.x <= b.hi.x + reach.x && c.y >= b.lo.y - reach.y &&
           c.y <= b.hi.y + reach.y && c.z >= b.lo.z - reach.z && c.z <= b.hi.z + reach.z;
}

void CellPartition::destinations(const GridGeometry& grid, uint32_t cell, glm::dvec3 reach,
                                 std::vector<int>& parts) const {
    const glm::dvec3 c = cell_point(grid, cell);
    parts.clear();
    parts.push_back(0);
    for (size_t p = 0; p < boxes_.size(); ++p) {
        const PartBox& b = boxes_[p];
        if (c.x >= b.lo.x && c.x < b.hi.x && c.y >= b.lo.y && c.y < b.hi.y && c.z >= b.lo.z &&
            c.z < b.hi.z)
            parts[0] = int(p);
    }
    for (size_t p = 0; p < boxes_.size(); ++p) {
        const PartBox& b = boxes_[p];
        if (int(p) != parts[0] && c.x >= b.lo.x - reach.x && c.x <= b.hi.x + reach.x &&
            c.y >= b.lo.y - reach.y && c.y <= b.hi.y + reach.y && c.z >= b.lo.z - reach.z &&
            c.z <= b.hi.z + reach.z)
            parts.push_back(int(p));
    }
}

}  // namespace buoy
