#include "render/volume.h"

#include <algorithm>
#include <bit>
#include <cmath>

#include <glm/geometric.hpp>

namespace zs {
namespace {

/// Early termination: below this transmittance what lies behind adds under 0.1%.
constexpr double opaque_transmittance = 1e-3;

uint64_t mix(uint64_t h, double v) {
  // splitmix64's finaliser over the bits of each coordinate.
  h ^= std::bit_cast<uint64_t>(v) + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
  h ^= h >> 30;
  h *= 0xbf58476d1ce4e5b9ull;
  h ^= h >> 27;
  h *= 0x94d049bb133111ebull;
  return h ^ (h >> 31);
}

/// A number in [0, 1) that depends only on the ray.
double ray_hash(const glm::dvec3& o, const glm::dvec3& d) {
  uint64_t h = 0;
  for (int i = 0; i < 3; ++i) h = mix(mix(h, o[i]), d[i]);
  return static_cast<double>(h >> 11) * 0x1p-53;
}

}  // namespace

VolumeStats& VolumeStats::operator+=(const VolumeStats& o) {
  rays += o.rays;
  samples += o.samples;
  early_terminations += o.early_terminations;
  shadow_rays += o.shadow_rays;
  shadow_samples += o.shadow_samples;
  nonfinite += o.nonfinite;
  doubling_sum += o.doubling_sum;
  doubling_max = std::max(doubling_max, o.doubling_max);
  return *this;
}

VolumeSet::VolumeSet(const std::vector<Volume>& volumes, const std::vector<Light>& lights)
    : lights_(lights) {
  for (const Volume& v : volumes) volumes_.push_back(&v);
}

void VolumeSet::spans(const glm::dvec3& o, const glm::dvec3& d, double t_min, double t_max,
                      std::vector<Span>& out) const {
  out.clear();
  for (const Volume* v : volumes_) {
    Span s{0, 0, v, {}, {}};
    v->to_object(o, d, s.origin, s.direction);
    const auto range = v->bounds().clip(s.origin, s.direction, t_min, t_max);
    if (!range || !(range->second > range->first)) continue;
    s.t0 = range->first;
    s.t1 = range->second;
    out.push_back(s);
  }
}

glm::dvec3 VolumeSet::lit_color(const Volume& volume, const glm::dvec3& local,
                                const glm::dvec3& world, const glm::dvec3& d,
                                const glm::dvec3& albedo) const {
  // As a scene material of diffuse colour `albedo`: ambient ambient_per_diffuse × albedo, and
  // the same light term (scene/shading_model) with Phong's specular 0.3, shininess 40.
  static const Material material = [] {
    Material m;
    m.model = &phong_model();
    m.specular = glm::dvec3(0.3);
    m.shininess = 40;
    return m;
  }();
  glm::dvec3 color = ambient_per_diffuse * albedo;
  glm::dvec3 n = volume.normal_to_world(volume.gradient(local));
  const double length = glm::length(n);
  if (!(length > 0)) return color;
  n /= -length;  // density grows inwards: −∇ points out
  if (glm::dot(n, d) > 0) n = -n;
  for (const Light& light : lights_) {
    const glm::dvec3 l =
        light.directional ? -light.direction : glm::normalize(light.position - world);
    const double n_dot_l = glm::dot(n, l);
    if (n_dot_l <= 0) continue;
    color += light.radiance * light_term(*material.model, albedo, material.specular,
                                         material.shininess, n, l, -d, n_dot_l);
  }
  return color;
}

template <bool with_color>
VolumeSegment VolumeSet::integrate(const glm::dvec3& o, const glm::dvec3& d, double t_min,
                                   double t_max, VolumeStats& stats) const {
  VolumeSegment out;
  // Scenes have a handful of volumes: a small per-thread buffer, no allocation per ray.
  thread_local std::vector<Span> active;
  spans(o, d, t_min, t_max, active);
  if (active.empty()) return out;
  with_color ? ++stats.rays : ++stats.shadow_rays;
  uint64_t& samples = with_color ? stats.samples : stats.shadow_samples;

  // Stretches between consecutive span ends see a fixed set of volumes.
  thread_local std::vector<double> ends;
  ends.clear();
  for (const Span& s : active) {
    ends.push_back(s.t0);
    ends.push_back(s.t1);
  }
  std::sort(ends.begin(), ends.end());

  double transmittance = 1;
  glm::dvec3 color(0);
  // The same composite with twice the step (every other sample), for the doubling estimate.
  double transmittance2 = 1;
  glm::dvec3 color2(0);
  bool terminated = false;
  bool jitter = false;
  for (const Span& s : active) jitter = jitter || s.volume->jitter;
  const double offset = jitter ? ray_hash(o, d) : 0.5;
  for (size_t e = 0; e + 1 < ends.size() && !terminated; ++e) {
    const double a = ends[e], b = ends[e + 1];
    if (!(b > a)) continue;
    double step = 0;
    for (const Span& s : active)
      if (s.t0 <= a && s.t1 >= b) step = step == 0 ? s.volume->step() : std::min(step, s.volume->step());
    if (step == 0) continue;  // a gap between volumes
    const double steps = std::ceil((b - a) / step);
    const auto n = static_cast<uint64_t>(steps);
    const double ds = (b - a) / steps;
    for (uint64_t k = 0; k < n; ++k) {
      const double t = a + (static_cast<double>(k) + offset) * ds;
      double mu = 0;
      glm::dvec3 emitted(0);  // Σ μ_v·c_v
      for (const Span& s : active) {
        if (!(s.t0 <= a && s.t1 >= b)) continue;
        bool nonfinite = false;
        const glm::dvec3 local = s.origin + t * s.direction;
        const double density = s.volume->density(local, nonfinite);
        ++samples;
        if (nonfinite) ++stats.nonfinite;
        const TransferPoint p = s.volume->transfer().at(density);
        mu += p.opacity;
        if constexpr (with_color) {
          if (p.opacity > 0)
            emitted += p.opacity * (s.volume->lit ? lit_color(*s.volume, local, o + t * d, d, p.color)
                                                  : p.color);
        }
      }
      if (mu <= 0) continue;
      const double alpha = 1 - std::exp(-mu * ds);
      if constexpr (with_color) {
        // Front to back: c += (1 − α_acc)·α_i·c_i with c_i = Σμ_v·c_v / Σμ_v, α_acc = 1 − T.
        color += transmittance * alpha / mu * emitted;
        if (k % 2 == 0) {
          const double h2 = k + 1 < n ? 2 * ds : ds;
          const double alpha2 = 1 - std::exp(-mu * h2);
          color2 += transmittance2 * alpha2 / mu * emitted;
          transmittance2 *= 1 - alpha2;
        }
      }
      transmittance *= 1 - alpha;
      if (transmittance < opaque_transmittance) {
        terminated = true;
        break;
      }
    }
  }
  if constexpr (with_color) {
    const glm::dvec3 diff = glm::abs(color - color2);
    const double doubling = std::max({diff.r, diff.g, diff.b});
    stats.doubling_sum += doubling;
    stats.doubling_max = std::max(stats.doubling_max, doubling);
    if (terminated) ++stats.early_terminations;
  }
  out.color = color;
  out.transmittance = terminated ? 0 : transmittance;
  return out;
}

VolumeSegment VolumeSet::march(const glm::dvec3& o, const glm::dvec3& d, double t_min,
                               double t_max, VolumeStats& stats) const {
  return integrate<true>(o, d, t_min, t_max, stats);
}

double VolumeSet::transmittance(const glm::dvec3& o, const glm::dvec3& d, double t_min,
                                double t_max, VolumeStats& stats) const {
  return integrate<false>(o, d, t_min, t_max, stats).transmittance;
}

}  // namespace zs
