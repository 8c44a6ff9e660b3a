// The OpenCL generator against the reference at texel centres (label `opencl`; skipped with a
// message where no OpenCL device exists).
#include <cmath>
#include <cstdio>
#include <numbers>

#include <gtest/gtest.h>

#include "skylut/generator.hpp"
#include "skylut/reference.hpp"
#include "skylut/texel_geometry.hpp"
#include "skylut_math/shared_math.hpp"

namespace {
using namespace skylut;
namespace d = skylut::shared_f64;

std::unique_ptr<OpenClGenerator> make_generator() {
  if (list_opencl_devices().empty()) return nullptr;
  return std::make_unique<OpenClGenerator>();
}

#define REQUIRE_OPENCL(gen)                                                              \
  auto gen = make_generator();                                                           \
  if (!gen) GTEST_SKIP() << "no OpenCL device (install pocl-opencl-icd); generator not tested"

// Geometry of a scattering texel as an eval geometry: azimuth from nu, mu, mu_s.
Geometry texel_geometry(double h, double mu, double mu_s, double nu) {
  const double s = std::sqrt(std::max(0.0, (1 - mu * mu) * (1 - mu_s * mu_s)));
  const double cos_az = s > 0 ? std::clamp((nu - mu * mu_s) / s, -1.0, 1.0) : 1.0;
  const double deg = 180.0 / std::numbers::pi;
  return {h, std::acos(mu) * deg, std::acos(mu_s) * deg, std::acos(cos_az) * deg};
}

TEST(Generator, TexelsMatchReference) {
  REQUIRE_OPENCL(gen);
  const Atmosphere atm = preset_atmosphere("earth");
  BakeOptions o;
  o.transmittance_size_mu = 1024;
  o.transmittance_size_r = 256;
  o.scattering_size_r = 8;
  o.scattering_size_mu = 32;
  o.scattering_size_mu_s = 8;
  o.scattering_size_nu = 4;
  const auto baked = gen->bake(atm, o);
  const ReferenceIntegrator ref(atm, ReferenceOptions{1e-9});
  const auto& s = *baked.scattering;
  const auto rows = view_texels(atm, o.scattering_size_r, o.scattering_size_mu);
  const auto mus = scattering_mu_s(atm, o.scattering_size_mu_s, s.meta.mu_s_min);
  double worst = 0;
  for (int i_r = 0; i_r < o.scattering_size_r; i_r += 3)
    for (int i_mu = 0; i_mu < o.scattering_size_mu; i_mu += 5)
      for (int i_mus = 0; i_mus < o.scattering_size_mu_s; i_mus += 3)
        for (int i_nu = 0; i_nu < o.scattering_size_nu; ++i_nu) {
          const auto& row = rows[i_r * o.scattering_size_mu + i_mu];
          const double nu = scattering_nu(i_nu, o.scattering_size_nu, row.mu, mus[i_mus]);
          const Geometry g = texel_geometry(row.altitude_m, row.mu, mus[i_mus], nu);
          const auto r = ref.evaluate(g);
          const int x = i_nu * o.scattering_size_mu_s + i_mus, y = i_r * o.scattering_size_mu + i_mu;
          const double pr = 3.0 / (16 * std::numbers::pi) * (1 + nu * nu);
          for (int c = 0; c < 3; ++c) {
            const double length = row.hits_ground ? d::skylut_distance_to_ground(atm.bottom_radius_m, row.altitude_m, row.mu)
                                                  : d::skylut_distance_to_top(atm.bottom_radius_m, atm.thickness_m(), row.altitude_m, row.mu);
            if (length <= 0.0) continue;
            const double want = r.rayleigh[c] / pr * atm.thickness_m() / length;
            const double got = s.at(x, y, c);
            const double e = std::abs(got - want) / std::max(want, 1e-12);
            if (e > worst) {
              worst = e;
              std::printf("i_r %d i_mu %d i_mus %d i_nu %d (h %.1f vz %.4f sz %.3f az %.2f) got %.6g want %.6g err %.3g ground %d\n",
                          i_r, i_mu, i_mus, i_nu, g.altitude_m, g.view_zenith_deg, g.sun_zenith_deg,
                          g.azimuth_deg, got, want, e, row.hits_ground);
            }
          }
        }
  EXPECT_LT(worst, 1e-3);
}

}  // namespace
