// Scene profiles into bake options (docs/profiles.md).
#include "skylut/generator/generator.hpp"

namespace skylut::generator {

BakeOptions apply_profile(BakeOptions o, const scene_profiles::SceneProfile& p, const atmosphere::Atmosphere& atmosphere) {
  scene_profiles::validate_profile(p, atmosphere);
  const scene_profiles::Range h = p.altitudes(atmosphere);
  o.transmittance = p.transmittance;
  o.scattering = p.scattering;
  // An unrestricted altitude axis stays "to the top" (-1): the options then follow an
  // atmosphere whose thickness changes (the viewer's edits).
  o.altitude_min_m = h.min;
  o.altitude_max_m = p.altitude_m ? h.max : -1.0;
  o.sun_zenith_min_deg = p.sun_zenith_deg.min;
  o.sun_zenith_max_deg = p.sun_zenith_deg.max;
  o.rayleigh = p.rayleigh;
  o.mie = p.mie;
  o.scattering_precision = p.scattering_precision;
  auto size = [](int from_profile, int& option) {
    if (from_profile > 0) option = from_profile;
  };
  size(p.transmittance_size_mu, o.transmittance_size_mu);
  size(p.transmittance_size_r, o.transmittance_size_r);
  size(p.scattering_size_r, o.scattering_size_r);
  size(p.scattering_size_mu, o.scattering_size_mu);
  size(p.scattering_size_mu_s, o.scattering_size_mu_s);
  size(p.scattering_size_nu, o.scattering_size_nu);
  // A fixed axis has one texel; a range keeps at least two.
  if (h.fixed()) o.scattering_size_r = 1;
  else if (o.scattering_size_r == 1) o.scattering_size_r = BakeOptions{}.scattering_size_r;
  if (p.sun_zenith_deg.fixed()) o.scattering_size_mu_s = 1;
  else if (o.scattering_size_mu_s == 1) o.scattering_size_mu_s = BakeOptions{}.scattering_size_mu_s;
  o.profile_json = scene_profiles::profile_to_json(p);
  return o;
}

}  // namespace skylut::generator
