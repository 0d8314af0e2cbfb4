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
    // A window of a larger grid (GridGeometry::i0): its cells [first, first + n) along each
    // axis, whole numbers in float, the coordinates clamped into them and converted, then
    // counted from the window's first.
    const int i0 = grid.i0, j0 = grid.j0, k0 = grid.k0;
    const float first_x = float(i0), first_y = float(j0), first_z = float(k0);
    const float fnx = float(i0 + grid.nx), fny = float(j0 + grid.ny), fnz = float(k0 + grid.nz);
    const float last_x = float(i0 + grid.nx - 1), last_y = float(j0 + grid.ny - 1),
                last_z = float(k0 + grid.nz - 1);
    const int ny = grid.ny, nz = grid.nz;
    const VF vox = hn::Set(df, ox), voy = hn::Set(df, oy), voz = hn::Set(df, oz);
    const VF vinv = hn::Set(df, inv), vinv_z = hn::Set(df, inv_z);
    const VF vfx = hn::Set(df, first_x), vfy = hn::Set(df, first_y), vfz = hn::Set(df, first_z);
    const VF vnx = hn::Set(df, fnx), vny = hn::Set(df, fny), vnz = hn::Set(df, fnz);
    const VF vlx = hn::Set(df, last_x), vly = hn::Set(df, last_y), vlz = hn::Set(df, last_z);
    const VI vny_i = hn::Set(di, ny), vnz_i = hn::Set(di, nz);
    const VI vi0 = hn::Set(di, i0), vj0 = hn::Set(di, j0), vk0 = hn::Set(di, k0);
    const VI all_ones = hn::Set(di, -1), int_max = hn::Set(di, std::numeric_limits<int>::max());
    VI lo_v = int_max, hi_v = all_ones;
    size_t kept = 0;
    size_t i = begin;
    for (; i + lanes <= end; i += lanes) {
        const VF fx = hn::Mul(hn::Sub(hn::LoadU(df, x + i), vox), vinv);
        const VF fy = hn::Mul(hn::Sub(hn::LoadU(df, y + i), voy), vinv);
        const VF fz = hn::Mul(hn::Sub(hn::LoadU(df, z + i), voz), vinv_z);
        const auto inside_f = hn::And(hn::And(hn::And(hn::Ge(fx, vfx), hn::Ge(fy, vfy)),
                                              hn::And(hn::Ge(fz, vfz), hn::Lt(fx, vnx))),
                                      hn::And(hn::Lt(fy, vny), hn::Lt(fz, vnz)));
        // fx > first ? min(fx, last) : first, as the scalar steps (NaN to first).
        const VF cx = hn::IfThenElse(hn::Gt(fx, vfx), hn::Min(fx, vlx), vfx);
        const VF cy = hn::IfThenElse(hn::Gt(fy, vfy), hn::Min(fy, vly), vfy);
        const VF cz = hn::IfThenElse(hn::Gt(fz, vfz), hn::Min(fz, vlz), vfz);
        const VI ix = hn::Sub(hn::ConvertTo(di, cx), vi0);
        const VI iy = hn::Sub(hn::ConvertTo(di, cy), vj0);
        const VI iz = hn::Sub(hn::ConvertTo(di, cz), vk0);
        const VI k = hn::Add(hn::Mul(hn::Add(hn::Mul(ix, vny_i), iy), vnz_i), iz);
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
        const int inside = (fx >= first_x) & (fy >= first_y) & (fz >= first_z) & (fx < fnx) &
                           (fy < fny) & (fz < fnz);
        const float cx = fx > first_x ? (fx < last_x ? fx : last_x) : first_x;
        const float cy = fy > first_y ? (fy < last_y ? fy : last_y) : first_y;
        const float cz = fz > first_z ? (fz < last_z ? fz : last_z) : first_z;
        const int k = ((int(cx) - i0) * ny + (int(cy) - j0)) * nz + (int(cz) - k0);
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
