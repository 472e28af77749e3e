// roots/fixed_degree: the dispatch from a run-time degree to kernels compiled per degree: 2…8
// for the coherent camera sums (roots/coherent) and the line pencils' sums (roots/pencil), every
// degree 2…16 for the Bernstein conversion and isolation (roots/exclusion).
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

/// The highest degree a polynomial strategy sees (RayPolynomial::max_degree).
inline constexpr int every_degree_max = 16;

/// kernel(std::integral_constant<int, N>{}) for n = N in 2…every_degree_max, else the generic
/// kernel(std::integral_constant<int, 0>{}): for kernels small enough that fifteen copies
/// compile in seconds (measured: roots/exclusion.cpp 1.3 → 2.0 s, and 3.6 → 7.0 s in the ASan
/// build) and whose generic loop costs several times the unrolled one (de Casteljau's halving:
/// its triangle in registers instead of memory, 4× at degree 12).
template <class Kernel>
decltype(auto) with_every_degree(int n, Kernel&& kernel) {
  switch (n) {
    case 9: return kernel(std::integral_constant<int, 9>{});
    case 10: return kernel(std::integral_constant<int, 10>{});
    case 11: return kernel(std::integral_constant<int, 11>{});
    case 12: return kernel(std::integral_constant<int, 12>{});
    case 13: return kernel(std::integral_constant<int, 13>{});
    case 14: return kernel(std::integral_constant<int, 14>{});
    case 15: return kernel(std::integral_constant<int, 15>{});
    case 16: return kernel(std::integral_constant<int, 16>{});
    default: return with_fixed_degree(n, kernel);
  }
}

}  // namespace zs
