// Conversion of baked tables into the textures and parameter block the GLSL runtime samples
// (docs/glsl_api.md "What the engine uploads").
#include "skylut/runtime_cpp/engine_tables.hpp"

#include <cmath>
#include <numbers>

#include "skylut/scene_profiles/scene_profile.hpp"
#include "skylut_math/shared_math.hpp"

namespace skylut::runtime_cpp {
using namespace lut_formats;  // the table files and their metadata
namespace {

float f(double v) { return static_cast<float>(v); }

void copy_rgb(float (&dst)[3], const atmosphere::Rgb& src) {
  for (int c = 0; c < 3; ++c) dst[c] = f(src[c]);
}

// Channels [first, first + 3) of every texel of `table`, as RGBA with alpha 0. The table's
// rows are already the texture's rows (docs/lut_format.md): the scattering image's row
// y = i_r * size_mu + i_mu is row i_mu of 3D slice i_r, so copying in order gives the 3D
// layout (x fastest, then mu, then r).
std::vector<float> rgba_from_channels(const Table& table, int first) {
  const std::size_t texels = static_cast<std::size_t>(table.meta.width()) * table.meta.height();
  const std::size_t channels = static_cast<std::size_t>(table.channels());
  std::vector<float> out(texels * 4, 0.0f);
  for (std::size_t i = 0; i < texels; ++i)
    for (int c = 0; c < 3; ++c) out[i * 4 + c] = table.pixels[i * channels + first + c];
  return out;
}

}  // namespace

std::array<float, 2> scattering_sun_axis_bounds(const TableMetadata& s) {
  namespace sm = shared_math::f32;
  const float R = f(s.bottom_radius_m), H = f(s.top_radius_m - s.bottom_radius_m);
  return {sm::skylut_sun_axis_lo(R, H, f(s.altitude_min_m), f(s.mu_s_lo())),
          sm::skylut_sun_axis_hi(R, H, f(s.altitude_top_m()), f(s.mu_s_hi()))};
}

std::array<float, 2> multiple_sun_axis_bounds(const TableMetadata& s) {
  const SunCosineRange r = s.multiple_mu_s_range();
  return {f(r.lo), f(r.hi)};
}

std::array<float, 2> scattering_altitude_axis_bounds(const TableMetadata& s) {
  namespace sm = shared_math::f32;
  const float R = f(s.bottom_radius_m);
  return {sm::skylut_rho(R, f(s.altitude_min_m)), sm::skylut_rho(R, f(s.altitude_top_m()))};
}

SunDisc sun_disc(double angular_radius_rad) {
  // 1 - cos a = 2 sin^2(a / 2), without the cancellation of 1 - cos a in double.
  const double s = std::sin(0.5 * angular_radius_rad);
  return {std::cos(angular_radius_rad), 1.0 / (4.0 * std::numbers::pi * s * s)};
}

SkylutParamsBlock make_params_block(const atmosphere::Atmosphere& a, const TableMetadata* t,
                                    const TableMetadata* s, double sun_angular_radius_rad) {
  SkylutParamsBlock p{};
  copy_rgb(p.solar_irradiance, a.solar_irradiance);
  p.bottom_radius_m = f(a.bottom_radius_m);
  p.thickness_m = f(a.thickness_m());
  copy_rgb(p.rayleigh_scattering_per_m, a.rayleigh.scattering_per_m);
  copy_rgb(p.rayleigh_extinction_per_m, a.rayleigh.extinction_per_m);
  p.rayleigh_inverse_scale_height_per_m = f(a.rayleigh.density.inverse_scale_height_per_m());
  copy_rgb(p.mie_scattering_per_m, a.mie.scattering_per_m);
  copy_rgb(p.mie_extinction_per_m, a.mie.extinction_per_m);
  p.mie_inverse_scale_height_per_m = f(a.mie.density.inverse_scale_height_per_m());
  p.mie_g = f(a.mie_phase.g);
  p.mie_phase_model = a.mie_phase.type == atmosphere::PhaseType::henyey_greenstein ? 1.0f : 0.0f;
  p.sun_angular_radius_rad = f(sun_angular_radius_rad);
  const SunDisc disc = sun_disc(sun_angular_radius_rad);
  p.sun_cos_angular_radius = f(disc.cos_angular_radius);
  p.sun_disc_inverse_solid_angle_per_sr = f(disc.inverse_solid_angle_per_sr);
  p.has_rayleigh = a.rayleigh.present ? 1.0f : 0.0f;
  p.has_mie = a.mie.present ? 1.0f : 0.0f;
  if (a.absorption.present) {
    copy_rgb(p.absorption_extinction_per_m, a.absorption.extinction_per_m);
    p.absorption_inverse_scale_height_per_m = f(a.absorption.density.inverse_scale_height_per_m());
    p.absorption_tent_center_m = f(a.absorption.density.tent_center_altitude_m());
    p.absorption_tent_inverse_half_width_per_m = f(a.absorption.density.tent_inverse_half_width_per_m());
    p.has_absorption = 1.0f;
  }
  if (t) {
    p.transmittance_size_mu = f(t->size_mu);
    p.transmittance_size_r = f(t->size_r);
  }
  if (s) {
    p.mu_s_min = f(s->mu_s_min);
    p.scattering_size_r = f(s->size_r);
    p.scattering_size_mu = f(s->size_mu);
    p.scattering_size_mu_s = f(s->size_mu_s);
    p.scattering_size_nu = f(s->size_nu);
    p.scattering_has_rayleigh = s->rayleigh ? 1.0f : 0.0f;
    p.scattering_has_mie = s->mie ? 1.0f : 0.0f;
    p.scattering_altitude_min_m = f(s->altitude_min_m);
    p.scattering_altitude_max_m = f(s->altitude_top_m());
    const auto crop = scattering_sun_axis_bounds(*s);
    p.scattering_x_mu_s_lo = crop[0];
    p.scattering_x_mu_s_hi = crop[1];
    const auto rho = scattering_altitude_axis_bounds(*s);
    p.scattering_rho_min_m = rho[0];
    p.scattering_rho_max_m = rho[1];
    p.scattering_has_multiple = s->multiple ? 1.0f : 0.0f;
    const auto multiple_mu_s = multiple_sun_axis_bounds(*s);
    p.multiple_mu_s_lo = multiple_mu_s[0];
    p.multiple_mu_s_hi = multiple_mu_s[1];
  }
  return p;
}

EngineTables make_engine_tables(const atmosphere::Atmosphere& atmosphere, const std::optional<Table>& t,
                                const std::optional<Table>& s, double sun_angular_radius_rad) {
  EngineTables out;
  out.params = make_params_block(atmosphere, t ? &t->meta : nullptr, s ? &s->meta : nullptr,
                                 sun_angular_radius_rad);
  if (t) {
    out.transmittance = EngineTexture{"transmittance", 2, t->meta.size_mu, t->meta.size_r, 1,
                                      rgba_from_channels(*t, 0)};
  }
  if (s) {
    const int w = s->meta.width(), h = s->meta.size_mu, d = s->meta.size_r;
    const TableMetadata& m = s->meta;
    if (m.rayleigh) {
      out.scattering_rayleigh = EngineTexture{"scattering_rayleigh", 3, w, h, d,
                                              rgba_from_channels(*s, first_channel(m, ScatteringComponent::rayleigh))};
      if (m.multiple) {  // stacked after the Rayleigh slices (a bake refuses it without Rayleigh)
        const std::vector<float> multiple = rgba_from_channels(*s, first_channel(m, ScatteringComponent::multiple));
        out.scattering_rayleigh->rgba.insert(out.scattering_rayleigh->rgba.end(), multiple.begin(), multiple.end());
        out.scattering_rayleigh->depth = 2 * d;
      }
    }
    if (m.mie)
      out.scattering_mie = EngineTexture{"scattering_mie", 3, w, h, d,
                                         rgba_from_channels(*s, first_channel(m, ScatteringComponent::mie))};
    if (!m.mie) out.glsl_defines.push_back("SKYLUT_NO_MIE");
    if (!m.rayleigh) out.glsl_defines.push_back("SKYLUT_NO_RAYLEIGH");
    if (!m.multiple) out.glsl_defines.push_back("SKYLUT_NO_MULTIPLE_SCATTERING");
    if (m.size_r == 1) out.glsl_defines.push_back("SKYLUT_FIXED_ALTITUDE");
    if (m.size_mu_s == 1) out.glsl_defines.push_back("SKYLUT_FIXED_SUN");
    if (!m.profile_json.empty()) {
      try {
        if (!scene_profiles::parse_profile_json(m.profile_json, "skylut:profile").camera_leaves_atmosphere)
          out.glsl_defines.push_back("SKYLUT_CAMERA_INSIDE");
      } catch (const scene_profiles::ProfileError&) {  // a profile this version cannot read: no switch
      }
    }
  }
  return out;
}

std::string EngineTables::glsl_define_lines() const {
  std::string out;
  for (const auto& d : glsl_defines) out += "#define " + d + "\n";
  return out;
}

EngineTables load_engine_tables(const std::filesystem::path& dir, double sun_angular_radius_rad) {
  BakedDirectory baked = load_directory(dir);
  const atmosphere::Atmosphere atmosphere =
      atmosphere::parse_atmosphere_json(baked.manifest.atmosphere_json, (dir / kManifestFile).string());
  return make_engine_tables(atmosphere, baked.transmittance, baked.scattering, sun_angular_radius_rad);
}

}  // namespace skylut::runtime_cpp
