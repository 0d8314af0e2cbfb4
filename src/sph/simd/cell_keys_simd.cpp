// assign_cell_keys: the grid keys of many particles per instruction (Highway, dynamic
// dispatch: foreach_target.h compiles this file once per target).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "sph/simd/cell_keys_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "sph/cell_keys.hpp"
#include "sph/simd/simd_dispatch.hpp"

HWY_BEFORE_NAMESPACE();
namespace buoy {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// GridGeometry::key_of without branches: the coordinates are clamped into the grid before
// the conversion (NaN to 0), and a mask of the points inside (NaN fails every comparison)
// turns the others' keys into kOutsideKey, all ones. Keys fit an int: the grid has fewer than
// 2^31 cells (check_size in sim/simulation.cpp). The lanes that do not fill a vector take the same
// steps one at a time.
KeySpan AssignCellKeys(const GridGeometry& grid, const float* HWY_RESTRICT x,
                       const float* HWY_RESTRICT y, const float* HWY_RESTRICT z, size_t begin,
                       size_t end, uint32_t* HWY_RESTRICT keys) {
    const hn::ScalableTag<float> df;
    const hn::RebindToSigned<decltype(df)> di;
    using VF = hn::Vec<decltype(df)>;
    using VI = hn::Vec<decltype(di)>;
    const size_t lanes = hn::Lanes(df);
    const float ox = grid.origin.x, oy = grid.origin.y, oz = grid.origin.z;
    const float inv = grid.inv_cell, inv_z = grid.inv_cell_z;
    const float fnx = float(grid.nx), fny = float(grid.ny), fnz = float(grid.nz);
    const float last_x = float(grid.nx - 1), last_y = float(grid.ny - 1),
                last_z = float(grid.nz - 1);
    const int ny = grid.ny, nz = grid.nz;
    const VF vox = hn::Set(df, ox), voy = hn::Set(df, oy), voz = hn::Set(df, oz);
    const VF vinv = hn::Set(df, inv), vinv_z = hn::Set(df, inv_z), zero = hn::Zero(df);
    const VF vnx = hn::Set(df, fnx), vny = hn::Set(df, fny), vnz = hn::Set(df, fnz);
    const VF vlx = hn::Set(df, last_x), vly = hn::Set(df, last_y), vlz = hn::Set(df, last_z);
    const VI vny_i = hn::Set(di, ny), vnz_i = hn::Set(di, nz);
    const VI all_ones = hn::Set(di, -1), int_max = hn::Set(di, std::numeric_limits<int>::max());
    VI lo_v = int_max, hi_v = all_ones;
    size_t kept = 0;
    size_t i = begin;
    for (; i + lanes <= end; i += lanes) {
        const VF fx = hn::Mul(hn::Sub(hn::LoadU(df, x + i), vox), vinv);
        const VF fy = hn::Mul(hn::Sub(hn::LoadU(df, y + i), voy), vinv);
        const VF fz = hn::Mul(hn::Sub(hn::LoadU(df, z + i), voz), vinv_z);
        const auto inside_f = hn::And(hn::And(hn::And(hn::Ge(fx, zero), hn::Ge(fy, zero)),
                                              hn::And(hn::Ge(fz, zero), hn::Lt(fx, vnx))),
                                      hn::And(hn::Lt(fy, vny), hn::Lt(fz, vnz)));
        // fx > 0 ? min(fx, last) : 0, as the scalar steps (NaN to 0).
        const VF cx = hn::IfThenElseZero(hn::Gt(fx, zero), hn::Min(fx, vlx));
        const VF cy = hn::IfThenElseZero(hn::Gt(fy, zero), hn::Min(fy, vly));
        const VF cz = hn::IfThenElseZero(hn::Gt(fz, zero), hn::Min(fz, vlz));
        const VI k = hn::Add(
            hn::Mul(hn::Add(hn::Mul(hn::ConvertTo(di, cx), vny_i), hn::ConvertTo(di, cy)), vnz_i),
            hn::ConvertTo(di, cz));
        const auto inside = hn::RebindMask(di, inside_f);
        hn::StoreU(hn::IfThenElse(inside, k, all_ones), di, reinterpret_cast<int32_t*>(keys + i));
        lo_v = hn::Min(lo_v, hn::IfThenElse(inside, k, int_max));
        hi_v = hn::Max(hi_v, hn::IfThenElse(inside, k, all_ones));
        kept += hn::CountTrue(df, inside_f);
    }
    HWY_ALIGN int32_t lo_lanes[hn::MaxLanes(di)], hi_lanes[hn::MaxLanes(di)];
    hn::Store(lo_v, di, lo_lanes);
    hn::Store(hi_v, di, hi_lanes);
    int lo = std::numeric_limits<int>::max(), hi = -1;
    for (size_t q = 0; q < lanes; ++q)
        lo = std::min(lo, lo_lanes[q]), hi = std::max(hi, hi_lanes[q]);
    for (; i < end; ++i) {
        const float fx = (x[i] - ox) * inv, fy = (y[i] - oy) * inv, fz = (z[i] - oz) * inv_z;
        const int inside =
            (fx >= 0.0f) & (fy >= 0.0f) & (fz >= 0.0f) & (fx < fnx) & (fy < fny) & (fz < fnz);
        const float cx = fx > 0.0f ? (fx < last_x ? fx : last_x) : 0.0f;
        const float cy = fy > 0.0f ? (fy < last_y ? fy : last_y) : 0.0f;
        const float cz = fz > 0.0f ? (fz < last_z ? fz : last_z) : 0.0f;
        const int k = (int(cx) * ny + int(cy)) * nz + int(cz);
        keys[i] = inside ? uint32_t(k) : kOutsideKey;
        if (inside) lo = std::min(lo, k), hi = std::max(hi, k), ++kept;
    }
    KeySpan span;
    if (kept > 0) span.lo = uint32_t(lo), span.hi = uint32_t(hi);
    span.kept = uint32_t(kept);
    return span;
}

}  // namespace HWY_NAMESPACE
}  // namespace buoy
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace buoy {
HWY_EXPORT(AssignCellKeys);

KeySpan assign_cell_keys(const GridGeometry& grid, const float* x, const float* y, const float* z,
                         size_t begin, size_t end, uint32_t* keys, const SimdChoice& simd) {
    return BUOY_DISPATCH(AssignCellKeys, simd)(grid, x, y, z, begin, end, keys);
}

}  // namespace buoy
#endif  // HWY_ONCE
