// Stress suite, part 2: the float32 shared math (skylut::shared_math::f32, what the OpenCL kernels,
// the GLSL runtime and the CPU sampler compute) against the same functions in double
// (skylut::shared_math::f64, what the reference uses) at the geometry extremes of every planet of the
// parameter sets (docs/testing.md). Both are evaluated at the same inputs (the float inputs,
// widened), so what is compared is float32 rounding alone, and every bound is a rounding-error
// bound derived from the formula (u = 2^-24, the unit roundoff of float; each rounding adds at
// most u relative to the value it rounds; sums of terms of mixed sign are bounded against the
// sum of their magnitudes, Higham's gamma_n). No device needed (label `stress`).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include <gtest/gtest.h>

#include "skylut_math/shared_math.hpp"
#include "stress_cases.hpp"

namespace {
using namespace skylut;
using namespace skylut::stress;
namespace f = skylut::shared_math::f32;
namespace d = skylut::shared_math::f64;

constexpr double u = 0x1p-24;  // unit roundoff of float32 (round to nearest)

struct Planet {
  std::string name;
  float R, H;  // the float values the float32 code gets; the double code gets them widened
};

// The distinct planets of the parameter sets (the others share the earth's radii).
std::vector<Planet> planets() {
  std::vector<Planet> out;
  std::set<std::pair<double, double>> seen;
  for (const ParameterSet& p : parameter_sets()) {
    const atmosphere::Atmosphere& a = p.atmosphere;
    if (!seen.insert({a.bottom_radius_m, a.thickness_m()}).second) continue;
    out.push_back({p.name, float(a.bottom_radius_m), float(a.thickness_m())});
  }
  return out;
}

// Altitudes: the extremes plus 1 m, 1 km (inside the shell) and 1 mm below the top.
std::vector<float> altitudes(const Planet& p) {
  atmosphere::Atmosphere a;
  a.bottom_radius_m = p.R;
  a.top_radius_m = double(p.R) + double(p.H);
  std::vector<float> out;
  for (const NamedValue& v : stress_altitudes(a)) out.push_back(float(v.value));
  for (double h : {1.0, 1000.0, double(p.H) - 1e-3})
    if (h < p.H) out.push_back(float(h));
  return out;
}

// View cosines: the grid's views at this altitude (incl. the horizon +-1e-3 / 1e-6 rad and the
// limb from outside) plus 33 cosines evenly over [-1, 1], each rounded to float as a float view
// vector gives it.
std::vector<float> view_cosines(const Planet& p, float h) {
  atmosphere::Atmosphere a;
  a.bottom_radius_m = p.R;
  a.top_radius_m = double(p.R) + double(p.H);
  std::vector<float> out;
  for (const NamedValue& v : stress_views(a, h)) out.push_back(float(std::cos(v.value)));
  for (int k = 0; k <= 32; ++k) out.push_back(float(-1.0 + k / 16.0));
  return out;
}

// Worst error / bound ratio per function, printed (docs/testing.md quotes them).
struct Worst {
  double ratio = 0.0;
  std::size_t cases = 0;
  void add(double error, double bound) {
    ratio = std::max(ratio, bound > 0 ? error / bound : (error > 0 ? INFINITY : 0.0));
    ++cases;
  }
};

TEST(StressSharedMath, Float32WithinDerivedBoundsOfDouble) {
  Worst horizon, top, top_outside, discriminant, ground, ground_flag, outside_flag, radius, altitude, x_r;
  std::size_t flag_band = 0;
  for (const Planet& p : planets()) {
    const double R = p.R, H = p.H;
    for (const float hf : altitudes(p)) {
      const double h = hf;
      const double hc = std::max(h, 0.0);  // the functions are for h >= 0 (callers clamp)
      const float hcf = float(hc);
      SCOPED_TRACE(p.name + " h=" + std::to_string(h));
      // Horizon cosine: c = h (2R + h) (2 roundings), sqrt (halves them, +1), r = R + h (1), the
      // quotient (1): <= 4u relative; bound 6u.
      {
        const double want = d::skylut_horizon_mu(R, hc), got = f::skylut_horizon_mu(p.R, hcf);
        const double bound = 6 * u * std::abs(want);
        horizon.add(std::abs(got - want), bound);
        EXPECT_LE(std::abs(got - want), bound);
      }
      // Altitude axis x_r = rho(h) / rho(top): two square roots of 2-rounding products (2u each)
      // and a quotient: <= 5u relative; bound 8u. (Inside the shell only.)
      if (hc <= H) {
        const double want = d::skylut_x_r(R, H, hc), got = f::skylut_x_r(p.R, p.H, hcf);
        const double bound = 8 * u * want;
        x_r.add(std::abs(got - want), bound);
        EXPECT_LE(std::abs(got - want), bound);
      }
      for (const float muf : view_cosines(p, hf)) {
        const double mu = muf;
        SCOPED_TRACE("mu=" + std::to_string(mu));
        const double r = R + hc, b = r * mu, c_ground = hc * (2 * R + hc);
        if (hc <= H) {
          // Distance to the top from inside: every operation in the chosen branch adds or
          // multiplies non-negative terms (the formula's point): b = r mu (2u), c = (H - h)(2R +
          // H + h) (4u), b^2 + c (6u), sqrt (4u), then root + |b| (5u) or c / (root + b) (10u):
          // <= 10u relative; bound 12u.
          const double want = d::skylut_distance_to_top(R, H, hc, mu);
          const double got = f::skylut_distance_to_top(p.R, p.H, hcf, muf);
          const double bound = 12 * u * want;
          top.add(std::abs(got - want), bound);
          EXPECT_LE(std::abs(got - want), bound);

          // Ground hit: D = b^2 - h (2R + h) cancels at the horizon. The decision takes the plain
          // float D: each term carries <= 5u relative, so |D_float - D| <= 6u (b^2 + c) (one more
          // for the subtraction), and the float and double decisions must agree wherever |D|
          // exceeds that band (8u: margin for the sign test on mu, exact); inside it either
          // answer is a correct rounding.
          // The distance takes the compensated D, which carries b = R mu + h mu, b^2 and c = 2R h +
          // h^2 each as a rounded value plus its exact rounding error (ray_sphere.glsl). What is
          // left: b's low part summed with 2 roundings (<= 4u^2 |b| off), b_lo^2 dropped (<= 9u^2
          // b^2), 2 b_hi b_lo and the low parts' sums rounded (<= 19u^2 b^2 together), the same
          // for c (<= 6u^2 c), the low parts' difference (<= 10u^2 (b^2 + c)) and the last sum and
          // the high parts' difference when Sterbenz does not apply (u |D| each): |D_comp - D| <=
          // 2u |D| + 48u^2 (b^2 + c); bound with 64u^2. Where the plain value already has |D| >=
          // (b^2 + c) / 16 the code returns it, with the plain bound 6u (b^2 + c) (17: margin).
          // (The double value compensated too: plain double would lose ~1e-16 (b^2 + c), which
          // at 1e-6 rad from the tangent is already 1e-10 of D.)
          const double D = d::skylut_ground_discriminant_compensated(R, hc, mu);
          const double S = b * b + c_ground;
          const double band = 8 * u * S;
          const double D_comp = f::skylut_ground_discriminant_compensated(p.R, hcf, muf);
          const double dD = std::max(2 * u * std::abs(D) + 64 * u * u * S, 17 * std::abs(D) >= S ? 6 * u * S : 0.0);
          discriminant.add(std::abs(D_comp - D), dD);
          EXPECT_LE(std::abs(D_comp - D), dD) << "mu " << mu;
          const bool want_ground = d::skylut_ray_hits_ground(R, hc, mu);
          const bool got_ground = f::skylut_ray_hits_ground(p.R, hcf, muf);
          if (std::abs(D) > band) {
            ground_flag.add(want_ground != got_ground ? 1.0 : 0.0, 0.5);
            EXPECT_EQ(got_ground, want_ground) << "D " << D << " band " << band;
          } else {
            ++flag_band;
          }
          if (want_ground && got_ground && D > dD) {
            // Distance to the ground t = c / (root + |b|), root = sqrt(D_comp): c (3u), |b| (2u),
            // the sum and the quotient (2u); root's error from D's, |dD| above (D > |dD|), is at
            // most |dD| / sqrt(D), plus u root for the sqrt itself.
            const double want_t = d::skylut_distance_to_ground(R, hc, mu);
            const double got_t = f::skylut_distance_to_ground(p.R, hcf, muf);
            const double root = std::sqrt(D);
            const double rel = 5 * u + (dD / root + u * root + 2 * u * std::abs(b)) /
                                           (root + std::abs(b));
            const double bound_t = rel * want_t;
            ground.add(std::abs(got_t - want_t), bound_t);
            EXPECT_LE(std::abs(got_t - want_t), bound_t);
          }
          // Points along the ray (ray-marching, shadow exits, aerial perspective): the radius and
          // the altitude at t. r(t)^2 = r^2 + t (2 r mu + t) and h(t) (2R + h(t)) = h (2R + h) +
          // t (2 r mu + t) are sums of mixed sign (downward rays): error <= gamma_6 times the sum
          // of the terms' magnitudes S (r rounded, 2 r mu 2 roundings, + t, * t, + first term).
          // r(t) = sqrt: |dr| <= 6u S / (2 r(t)) + u r(t) (the / 2 dropped: margin); h(t) = num /
          // (r(t) + R): |dh| <= (6u S_h + |h(t)| (|dr| + 2u (r(t) + R))) / (r(t) + R).
          const double length = want_ground ? d::skylut_distance_to_ground(R, hc, mu) : want;
          for (const double frac : {1e-6, 0.25, 0.5, 1.0}) {
            const float tf = float(frac * length);
            const double t = tf;
            const double r_t = d::skylut_radius_along_ray(R, hc, mu, t);
            const double s_r = r * r + t * (2 * r * std::abs(mu) + t);
            const double dr = 6 * u * s_r / std::max(r_t, 1e-300) + u * r_t;
            const double got_r = f::skylut_radius_along_ray(p.R, hcf, muf, tf);
            radius.add(std::abs(got_r - r_t), dr);
            EXPECT_LE(std::abs(got_r - r_t), dr) << "t=" << t;
            const double h_t = d::skylut_altitude_along_ray(R, hc, mu, t);
            const double s_h = c_ground + t * (2 * r * std::abs(mu) + t);
            const double dh = (6 * u * s_h + std::abs(h_t) * (dr + 2 * u * (r_t + R))) / (r_t + R);
            const double got_h = f::skylut_altitude_along_ray(p.R, hcf, muf, tf);
            altitude.add(std::abs(got_h - h_t), dh);
            EXPECT_LE(std::abs(got_h - h_t), dh) << "t=" << t;
          }
        } else {
          // From above the top: enters iff b < 0 and D = b^2 - (h - H)(2R + h + H) > 0, the same
          // cancellation at the limb as the ground's at the horizon (band 8u (b^2 + c)); the
          // entry distance c / (sqrt(D) + |b|) has the ground distance's bound.
          const double c_top = (h - H) * (2 * R + h + H);
          const double D = b * b - c_top;
          const double band = 8 * u * (b * b + c_top);
          const double want_t = d::skylut_distance_to_top_from_outside(R, H, h, mu);
          const double got_t = f::skylut_distance_to_top_from_outside(p.R, p.H, hf, muf);
          if (std::abs(D) > band || b >= 0) {
            outside_flag.add((want_t < 0) != (got_t < 0) ? 1.0 : 0.0, 0.5);
            EXPECT_EQ(got_t < 0, want_t < 0) << "D " << D << " band " << band;
          } else {
            ++flag_band;
          }
          if (want_t >= 0 && got_t >= 0 && D > band) {
            const double root = std::sqrt(D);
            const double rel = 5 * u + (6 * u * (b * b + c_top) / root + u * root + 2 * u * std::abs(b)) /
                                           (root + std::abs(b));
            top_outside.add(std::abs(got_t - want_t), rel * want_t);
            EXPECT_LE(std::abs(got_t - want_t), rel * want_t);
          }
        }
      }
    }
  }
  auto line = [](const char* name, const Worst& w) {
    std::printf("  %-34s %6zu cases, worst error / bound %.3f\n", name, w.cases, w.ratio);
  };
  std::printf("float32 shared math against double at the same inputs:\n");
  line("skylut_horizon_mu", horizon);
  line("skylut_x_r", x_r);
  line("skylut_distance_to_top", top);
  line("skylut_ground_discriminant_compensated", discriminant);
  line("skylut_ray_hits_ground (outside band)", ground_flag);
  line("skylut_distance_to_ground", ground);
  line("skylut_distance_to_top_from_outside", top_outside);
  line("enters the atmosphere (outside band)", outside_flag);
  line("skylut_radius_along_ray", radius);
  line("skylut_altitude_along_ray", altitude);
  std::printf("  %zu decisions inside the rounding band (either answer correct)\n", flag_band);
  const std::size_t total = horizon.cases + x_r.cases + top.cases + discriminant.cases + ground_flag.cases + ground.cases +
                            top_outside.cases + outside_flag.cases + radius.cases + altitude.cases;
  std::printf("  %zu cases in all\n", total);
  EXPECT_GT(total, 1000u);
}

}  // namespace
