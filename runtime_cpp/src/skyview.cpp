// Sky-view sizes from the scattering table's metadata (the parameter block's sizes).
#include "skylut/runtime_cpp/skyview.hpp"

#include <stdexcept>
#include <string>

namespace skylut::runtime_cpp {

SkyViewSize skyview_size(const SkylutParamsBlock& params, int refinement) {
  if (refinement < 1 || refinement > kMaxSkyViewRefinement)
    throw std::invalid_argument("sky-view refinement = " + std::to_string(refinement) + "; allowed: 1.." +
                                std::to_string(kMaxSkyViewRefinement));
  const int nu = static_cast<int>(params.scattering_size_nu);
  const int mu = static_cast<int>(params.scattering_size_mu);
  if (nu < 2 || mu < 4)
    throw std::invalid_argument("sky-view: the parameter block has no scattering table (size_nu = " +
                                std::to_string(nu) + ", size_mu = " + std::to_string(mu) +
                                "; expected size_nu >= 2, size_mu >= 4)");
  SkyViewSize s;
  s.size_nu = refinement * (nu - 1) + 1;
  s.size_mu = 2 * (refinement * (mu / 2 - 1) + 1);
  s.blocks = params.scattering_has_multiple > 0.5f ? 3 : 2;
  return s;
}

SkylutSkyViewBlock make_skyview_block(const SkyViewSize& size, double altitude_m, double mu_s) {
  SkylutSkyViewBlock b;
  b.size_nu = static_cast<float>(size.size_nu);
  b.size_mu = static_cast<float>(size.size_mu);
  b.altitude_m = static_cast<float>(altitude_m);
  b.mu_s = static_cast<float>(mu_s);
  return b;
}

}  // namespace skylut::runtime_cpp
