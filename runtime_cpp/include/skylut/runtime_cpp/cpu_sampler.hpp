// CPU sampler of baked tables, written from docs/lut_format.md and computing what the GLSL
// runtime computes: float32 arithmetic, cubic filtering of the transmittance table (4 x 4
// texels, never across the horizon seam; or bilinear), trilinear filtering with clamp-to-edge
// of the scattering table, and the manual interpolation across the view-sun axis.
// Every scalar formula is the shared math's (skylut::shared_math::f32: the mapping, texel
// addressing, cubic weights and stencils, view-sun slices, decode, d / H, camera entry, shadow
// exit), the same text the runtime compiles as GLSL. It is an independent cross-check of the
// runtime only in its structure: the texel loops, fetches and sums are written here in C++
// (and the 8-bit filtering-weight emulation, Filtering::gpu_8bit_weights, exists only here).
// `skylut eval --lut` reports its values next to the reference.
#pragma once

#include <array>
#include <filesystem>
#include <optional>
#include <vector>

#include "skylut/atmosphere/atmosphere.hpp"
#include "skylut/lut_formats/lut_file.hpp"

namespace skylut::runtime_cpp {

enum class Filtering {
  exact,             // float weights (what lavapipe and this sampler's default do)
  gpu_8bit_weights,  // weights rounded to 1/256, as real GPUs filter (the 8-bit fixed-point filter weights GL and Vulkan allow)
};

// How optical depth is interpolated in the transmittance table (docs/lut_format.md
// "Transmittance filtering"). cubic: separable cubic Lagrange from 4 x 4 texels, stencils
// kept inside the ray's half of the view axis and the table (the GLSL runtime's default);
// bilinear: GL_LINEAR (the runtime's SKYLUT_BILINEAR_TRANSMITTANCE; `Filtering` applies).
enum class TransmittanceFilter { cubic, bilinear };

struct SampledSky {
  bool hits_ground = false;
  bool misses_atmosphere = false;
  bool altitude_clamped = false;
  bool sun_below_table = false;       // sun below skylut:mu_s_min (the top's horizon, mapping 2):
                                      // the camera is in the shadow, answered by the shadow-exit
                                      // step, not by a clamped lookup
  // Outside the scattering table's domain (a scene profile's ranges, docs/lut_format.md
  // "Domain"): the lookup was clamped to the nearest altitude / sun zenith of the domain.
  bool altitude_outside_domain = false;
  bool sun_outside_domain = false;
  bool shadow_exit_outside_domain = false;  // the twilight step's lookup at the shadow's exit
  atmosphere::Rgb transmittance{1, 1, 1};         // camera to the ray's end (needs the transmittance table)
  // Solar irradiance applied (needs scattering): single scattering with its phase functions,
  // the multiple scattering (orders >= 2; 0 without the table's multiple component), and their
  // sum, the sky's radiance.
  atmosphere::Rgb rayleigh{}, mie{}, multiple{}, radiance{};
};

class CpuSampler {
 public:
  // Either table may be absent; sample() fills only what the present tables give.
  CpuSampler(const atmosphere::Atmosphere& atmosphere, std::optional<lut_formats::Table> transmittance,
             std::optional<lut_formats::Table> scattering, Filtering filtering = Filtering::exact,
             TransmittanceFilter transmittance_filter = TransmittanceFilter::cubic);

  // Validates the directory (check_directory) and loads what it holds.
  static CpuSampler load(const std::filesystem::path& dir, Filtering filtering = Filtering::exact,
                         TransmittanceFilter transmittance_filter = TransmittanceFilter::cubic);

  SampledSky sample(double altitude_m, double view_zenith_deg, double sun_zenith_deg,
                    double azimuth_deg) const;
  // What sample() gives of the view ray alone (transmittance, hits_ground, misses_atmosphere,
  // altitude_clamped), without the scattering lookups: the sun's ray and the ground's
  // transmittance of the irradiance functions.
  SampledSky sample_transmittance(double altitude_m, double view_zenith_deg) const;

  // Optical depth from altitude h along mu to the ray's end: the top for a sky ray, the
  // ground for a ground ray (`hits_ground`, decided once per ray), filtered in the table as
  // the TransmittanceFilter says (cubic by default; the 8-bit weights of `Filtering` apply to
  // bilinear only: the cubic weights are computed in the shader, exact on every GPU).
  std::array<float, 3> optical_depth(float altitude_m, float mu, bool hits_ground) const;
  // The same with the given filter (the twilight march looks up bilinearly).
  std::array<float, 3> optical_depth(float altitude_m, float mu, bool hits_ground, TransmittanceFilter filter) const;
  // The cubic filter alone (docs/lut_format.md "Transmittance filtering") at texel-space
  // position (s_mu, s_r): texel i's centre is s = i (s = u * size - 0.5), s_mu over the whole
  // width, clamped into the ray's half [0, size_mu/2 - 1] (sky) or [size_mu/2, size_mu - 1]
  // (ground). Needs size_mu/2 >= 4 and size_r >= 4.
  std::array<float, 3> cubic_optical_depth(float s_mu, float s_r, bool hits_ground) const;
  // Scattering without phase (S_rayleigh, S_mie) per docs/lut_format.md.
  void scattering(float altitude_m, float mu, float mu_s, float nu, bool hits_ground,
                  std::array<float, 3>& rayleigh, std::array<float, 3>& mie) const;
  // The multiple component (docs/lut_format.md "Multiple scattering"): orders >= 2 along the
  // whole view ray, phases included, per unit solar irradiance (1/sr); 0 without it.
  std::array<float, 3> multiple_scattering(float altitude_m, float mu, float mu_s, float nu, bool hits_ground) const;
  // Single scattering of the whole view ray (what sample() uses): scattering() at the camera, or,
  // for a camera in the planet's shadow, scattering() at the shadow's exit point times the
  // transmittance from the camera to it (docs/lut_format.md, "A sampler, step by step";
  // skylut_scattering_start). Without a transmittance table it is scattering().
  // Where the table cannot resolve the planet's shadow it is lit_march_scattering instead,
  // blended into the table's value at the band's edge (skylut_lit_march_weight). Returns false
  // if the shadow's exit lies outside the table's domain (clamped lookup).
  bool view_ray_scattering(float altitude_m, float mu, float mu_s, float nu, bool hits_ground,
                           std::array<float, 3>& rayleigh, std::array<float, 3>& mie) const;

  // view_ray_scattering from the tables alone: the shadow-exit lookup, never the march (what
  // the GLSL runtime's skylut_table_view_ray_scattering computes).
  bool table_view_ray_scattering(float altitude_m, float mu, float mu_s, float nu, bool hits_ground,
                                 std::array<float, 3>& rayleigh, std::array<float, 3>& mie) const;
  // The twilight march (docs/lut_format.md "A sampler, step by step"): single scattering
  // integrated over the lit part of the view ray (length d) with 16 Gauss-Legendre nodes per lit
  // interval, both transmittances from the transmittance table; the components the
  // scattering table holds. Needs a transmittance table.
  void lit_march_scattering(float altitude_m, float mu, float mu_s, float nu, float length_m, bool hits_ground,
                            std::array<float, 3>& rayleigh, std::array<float, 3>& mie) const;

  // Irradiance from the sky on a surface at altitude_m (docs/glsl_api.md "Sky irradiance"):
  // the integral of the radiance arriving over the hemisphere around the normal times the
  // cosine to it, by hemisphere_quadrature.glsl's rule (zenith_nodes x azimuth_nodes, the
  // runtime's SKYLUT_IRRADIANCE_* by default). The normal has zenith angle normal_zenith_deg and
  // azimuth normal_azimuth_deg from the sun's. Rays that hit the ground add the ground's
  // Lambertian reflection of direct sunlight (the atmosphere's ground_albedo, the sun's
  // transmittance at the point hit) times the view ray's transmittance; the ground's own sky
  // light is not reflected. The sun's disc is not included (sun_irradiance). Unit: the solar
  // irradiance's. Needs both tables.
  atmosphere::Rgb sky_irradiance(double altitude_m, double sun_zenith_deg, double normal_zenith_deg,
                                 double normal_azimuth_deg, int zenith_nodes = 0, int azimuth_nodes = 0) const;
  // Direct sunlight on the same surface: E T_sun max(cos(normal, sun), 0), 0 in the planet's
  // shadow (a point sun). Needs the transmittance table.
  atmosphere::Rgb sun_irradiance(double altitude_m, double sun_zenith_deg, double normal_zenith_deg,
                                 double normal_azimuth_deg) const;

  bool has_transmittance() const { return transmittance_.has_value(); }
  bool has_scattering() const { return scattering_.has_value(); }
  const lut_formats::TableMetadata* scattering_metadata() const { return scattering_ ? &scattering_->meta : nullptr; }
  const atmosphere::Atmosphere& atmosphere() const { return atmosphere_; }

 private:
  SampledSky sample_ray(double altitude_m, double view_zenith_deg, double sun_zenith_deg, double azimuth_deg,
                        bool with_scattering) const;
  // The components' S (the decoded, filtered texels times d / H) into out[c] for component c
  // (Rayleigh, Mie, multiple; null: not wanted), 0 where the table lacks one. With out[2] the
  // lookup is on the multiple component's sun axis, so the others are then null.
  using ComponentOut = std::array<std::array<float, 3>*, 3>;
  void components(float altitude_m, float mu, float mu_s, float nu, bool hits_ground, ComponentOut out) const;

  atmosphere::Atmosphere atmosphere_;
  std::optional<lut_formats::Table> transmittance_, scattering_;
  Filtering filtering_;
  TransmittanceFilter transmittance_filter_;
  // The scattering table's axis bounds, computed once ("Domain").
  std::array<float, 2> sun_crop_{0.0f, 1.0f};   // sun axis: crop of the full axis
  std::array<float, 2> rho_bounds_{0.0f, 0.0f};  // altitude axis: rho(h_min), rho(h_max), m
  std::array<float, 2> multiple_mu_s_{-1.0f, 1.0f};  // the multiple component's sun axis: mu_s range
};

// The sky's irradiance on the horizontal ground (altitude 0, facing up) at `count` (>= 2) sun
// zenith cosines evenly spaced from mu_s_lo to 1: what a renderer interpolates by each ground
// point's sun cosine to light its ground with sky light (the viewer does). CpuSampler's
// sky_irradiance with the default rule.
std::vector<atmosphere::Rgb> ground_sky_irradiance(const CpuSampler& sampler, double mu_s_lo, int count);
// The table the viewer and `skylut render --ground-albedo` light their ground with: 48 sun
// cosines from -0.2 (the sun 101.5 deg from the zenith: deep twilight) to 1, every 1.2 / 47.
inline constexpr double kGroundSkyMuLo = -0.2;
inline constexpr int kGroundSkySamples = 48;

}  // namespace skylut::runtime_cpp
