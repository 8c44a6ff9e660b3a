// The physical geometry at every texel centre of the tables, from the inverse mappings of the
// shared math evaluated in double (docs/lut_format.md). The generator bakes exactly these
// geometries; tests compare texels with the reference at them.
#pragma once

#include <vector>

#include "skylut/atmosphere/atmosphere.hpp"
#include "skylut/lut_formats/lut_file.hpp"

namespace skylut::lut_formats {

// One texel row of the (altitude, view) plane, shared by both tables: the view axis of
// size_mu texels is split at the horizon into a sky half and a ground half.
struct ViewTexel {
  double altitude_m;
  double mu;
  bool hits_ground;  // from the half the texel is in, never recomputed from mu
  double length_m;   // of the view ray, to the ground or the top, computed in double: float
                     // cannot get it at grazing rays (the tangent texel would lose ~500 m)
};
// Index i_r * size_mu + i_mu (the transmittance table's pixel y * width + x).
// The altitude axis covers [altitude_min_m, altitude_max_m] (a scene profile's domain; < 0:
// the top), one texel at altitude_min_m if size_r is 1.
// `axis`: the view axis of the single-scattering and transmittance tables, or the multiple
// component's own (mapping version 4: uniform in angle near the zenith and the nadir).
enum class ViewAxis { single, multiple };
std::vector<ViewTexel> view_texels(const atmosphere::Atmosphere& atmosphere, int size_r, int size_mu,
                                   double altitude_min_m = 0.0, double altitude_max_m = -1.0,
                                   ViewAxis axis = ViewAxis::single);

// mu_s per (i_r, i_mu_s), index i_r * size_mu_s + i_mu_s: the sun axis is relative to each
// altitude's horizon (mapping version 2), so every altitude slice has its own sun cosines.
// The domain as for view_texels, and sun cosines [mu_s_lo, mu_s_hi].
std::vector<double> scattering_mu_s(const atmosphere::Atmosphere& atmosphere, int size_r, int size_mu_s,
                                    double altitude_min_m = 0.0, double altitude_max_m = -1.0,
                                    double mu_s_lo = -1.0, double mu_s_hi = 1.0);
// mu_s per (i_r, i_mu_s) of the multiple component's sun axis (docs/lut_format.md "Multiple
// scattering"): uniform over `range` (TableMetadata::multiple_mu_s_range), the same at every
// altitude; indexed as scattering_mu_s.
std::vector<double> multiple_scattering_mu_s(int size_r, int size_mu_s, SunCosineRange range);

// nu of slice i_nu, clamped to what mu and mu_s allow.
double scattering_nu(int i_nu, int size_nu, double mu, double mu_s);

// The eval geometry (altitude, view zenith, sun zenith, azimuth in degrees) of a scattering
// texel's (h, mu, mu_s, nu): azimuth from the spherical law of cosines,
// cos(azimuth) = (nu - mu mu_s) / sqrt((1 - mu^2)(1 - mu_s^2)).
struct TexelAngles {
  double altitude_m, view_zenith_deg, sun_zenith_deg, azimuth_deg;
};
TexelAngles texel_angles(double altitude_m, double mu, double mu_s, double nu);

}  // namespace skylut::lut_formats
