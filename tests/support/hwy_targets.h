// The Highway targets this CPU runs, best first, for tests that dispatch code to each in turn
// (hwy::SetSupportedTargetsForTest), so every compiled copy of a per-target file is checked.
#pragma once

#include <cstdint>
#include <vector>

#include "hwy/targets.h"

namespace zs::testing_support {

inline std::vector<int64_t> hwy_targets() {
  std::vector<int64_t> list;
  for (int64_t t : {int64_t{HWY_AVX3}, int64_t{HWY_AVX2}, int64_t{HWY_SSE4}, int64_t{HWY_SCALAR}})
    if (hwy::SupportedTargets() & t) list.push_back(t);
  return list;
}

}  // namespace zs::testing_support
