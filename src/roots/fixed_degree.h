// roots/fixed_degree: one dispatch from a run-time degree to kernels compiled per degree, shared
// by the Bernstein conversion and isolation (roots/exclusion), the coherent camera sums
// (roots/coherent) and the line pencils' sums (roots/pencil).
#pragma once

#include <type_traits>

namespace zs {

/// The degrees with a kernel of their own: their loops unrolled, their sums in the generic
/// loop's order (so each kernel gives the generic loop's bits).
inline constexpr int fixed_degree_min = 2, fixed_degree_max = 8;

/// kernel(std::integral_constant<int, N>{}) for n = N in fixed_degree_min…fixed_degree_max;
/// kernel(std::integral_constant<int, 0>{}), the generic loop over the run-time n, otherwise.
template <class Kernel>
decltype(auto) with_fixed_degree(int n, Kernel&& kernel) {
  switch (n) {
    case 2: return kernel(std::integral_constant<int, 2>{});
    case 3: return kernel(std::integral_constant<int, 3>{});
    case 4: return kernel(std::integral_constant<int, 4>{});
    case 5: return kernel(std::integral_constant<int, 5>{});
    case 6: return kernel(std::integral_constant<int, 6>{});
    case 7: return kernel(std::integral_constant<int, 7>{});
    case 8: return kernel(std::integral_constant<int, 8>{});
    default: return kernel(std::integral_constant<int, 0>{});
  }
}

}  // namespace zs
