// Bounds::clip_rays (geom/bounds_wide) clips eight rays at once; each ray's answer must be
// Bounds::clip's to the bit — the same miss, the same range — on every Highway target, for
// boxes and spheres, rays that miss, graze, start inside, run parallel to a slab (1/0 = inf) or
// start on a slab plane (0·inf = NaN), and far-away origins.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <glm/geometric.hpp>

#include "geom/bounds.h"
#include "hwy/targets.h"
#include "../support/hwy_targets.h"

namespace zs {
namespace {

bool same_bits(double a, double b) { return std::bit_cast<uint64_t>(a) == std::bit_cast<uint64_t>(b); }

TEST(BoundsWide, EachRayIsClipsRangeToTheBit) {
  const Bounds all[] = {Bounds::box(glm::dvec3(-1.2, -0.4, -0.9), glm::dvec3(1.1, 0.6, 0.9)),
                        Bounds::sphere(1.8), Bounds::sphere(1e-3)};
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal;
  std::uniform_int_distribution<int> kind(0, 5);
  int inside = 0, outside = 0;
  for (int64_t target : testing_support::hwy_targets()) {
    hwy::SetSupportedTargetsForTest(target);
    SCOPED_TRACE(hwy::TargetName(target));
    for (const Bounds& bounds : all) {
      const double scale = bounds.kind == Bounds::Kind::sphere ? bounds.radius : 1.0;
      for (int batch = 0; batch < 500; ++batch) {
        ClipRays8 in;
        glm::dvec3 o[8], d[8];
        for (int l = 0; l < Bounds::max_clip_rays; ++l) {
          o[l] = glm::dvec3(normal(rng), normal(rng), normal(rng)) * (2.5 * scale);
          d[l] = glm::dvec3(normal(rng), normal(rng), normal(rng));
          switch (kind(rng)) {
            case 0: d[l].y = 0; break;                          // parallel to a slab
            case 1: o[l].x = bounds.lo.x, d[l].x = 0; break;    // on a slab plane: 0·inf
            case 2: o[l] *= 1e7; d[l] = -o[l]; break;           // far away, aimed at the centre
            case 3: o[l] *= 0.1; break;                         // inside
            default: break;
          }
          in.ox[l] = o[l].x, in.oy[l] = o[l].y, in.oz[l] = o[l].z;
          in.dx[l] = d[l].x, in.dy[l] = d[l].y, in.dz[l] = d[l].z;
          in.t_min[l] = l % 3 == 0 ? 0.5 : 0;
          in.t_max[l] = l % 4 == 0 ? 2.0 : 1e30;
        }
        ClipRanges8 out;
        bounds.clip_rays(in, out);
        for (int l = 0; l < Bounds::max_clip_rays; ++l) {
          const auto want = bounds.clip(o[l], d[l], in.t_min[l], in.t_max[l]);
          const bool got = (out.inside >> l) & 1u;
          ASSERT_EQ(got, want.has_value()) << "batch " << batch << " ray " << l;
          if (!want) {
            ++outside;
            continue;
          }
          ++inside;
          EXPECT_TRUE(same_bits(out.t0[l], want->first)) << out.t0[l] << " " << want->first;
          EXPECT_TRUE(same_bits(out.t1[l], want->second)) << out.t1[l] << " " << want->second;
        }
      }
    }
  }
  hwy::SetSupportedTargetsForTest(0);
  EXPECT_GT(inside, 2000);
  EXPECT_GT(outside, 2000);
}

}  // namespace
}  // namespace zs
