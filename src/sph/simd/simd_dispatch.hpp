#pragma once
// Calls the SIMD function FUNC (exported with HWY_EXPORT) on the target a world chose
// (SimdChoice), instead of Highway's process-wide choice (HWY_DYNAMIC_DISPATCH): the same
// table, indexed by the world's own entry.
#include <hwy/highway.h>

#include "sph/simd/simd_mode.hpp"

#define BUOY_DISPATCH(FUNC, choice) (*(HWY_DISPATCH_TABLE(FUNC)[(choice).dispatch_index]))
