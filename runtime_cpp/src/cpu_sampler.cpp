// Written from docs/lut_format.md; every step names the section it implements. The scalar
// formulas (texel addressing, cubic weights and stencils, the view-sun slices, the decode, the
// d / H factor, camera entry, the shadow exit) are the shared math's (skylut_math/lookup.glsl,
// camera_entry.glsl, ray_sphere.glsl), the ones the GLSL runtime calls; only the structure (loops
// over texels, the 8-bit weight emulation) is written here, independently of the runtime's.
#include "skylut/runtime_cpp/cpu_sampler.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "skylut/runtime_cpp/engine_tables.hpp"
#include "skylut_math/shared_math.hpp"

namespace skylut::runtime_cpp {
using namespace lut_formats;  // the table files and their metadata
namespace sm = shared_math::f32;
static_assert(kScatteringZero == shared_math::f64::kScatteringZero,
              "lut_formats::kScatteringZero must equal the shared math's SKYLUT_SCATTERING_ZERO");

namespace {
double radians(double deg) { return deg * std::numbers::pi / 180.0; }

// Texel-space position of texture coordinate u on an axis of n texels, as GL_LINEAR with
// GL_CLAMP_TO_EDGE finds it (skylut_texel_index / skylut_texel_fraction): index i0 in
// [0, n-2] and the weight of texel i0 + 1, rounded to 1/256 when emulating real GPUs' 8-bit
// filtering weights. An axis of one texel (a scene profile's fixed altitude or sun) gives
// i0 = 0, f = 0.
void locate(float u, int n, Filtering filtering, int& i0, float& f) {
  i0 = static_cast<int>(sm::skylut_texel_index(u, static_cast<float>(n)));
  f = sm::skylut_texel_fraction(u, static_cast<float>(n));
  if (filtering == Filtering::gpu_8bit_weights) f = std::round(f * 256.0f) / 256.0f;
}

// The four cubic Lagrange weights of a stencil at offset t from its first texel.
std::array<float, 4> cubic_weights(float t) {
  return {sm::skylut_cubic_weight(t, 0), sm::skylut_cubic_weight(t, 1), sm::skylut_cubic_weight(t, 2),
          sm::skylut_cubic_weight(t, 3)};
}

// First texel of the 4-texel stencil around s on texels lo .. lo + m - 1 (skylut_stencil_start).
int stencil_start(float s, int lo, int m) {
  return static_cast<int>(sm::skylut_stencil_start(s, float(lo), float(m)));
}
}  // namespace

CpuSampler::CpuSampler(const atmosphere::Atmosphere& atmosphere, std::optional<Table> transmittance,
                       std::optional<Table> scattering, Filtering filtering,
                       TransmittanceFilter transmittance_filter)
    : atmosphere_(atmosphere),
      transmittance_(std::move(transmittance)),
      scattering_(std::move(scattering)),
      filtering_(filtering),
      transmittance_filter_(transmittance_filter) {
  if (scattering_) {  // "Domain"
    sun_crop_ = scattering_sun_axis_bounds(scattering_->meta);
    rho_bounds_ = scattering_altitude_axis_bounds(scattering_->meta);
    multiple_mu_s_ = multiple_sun_axis_bounds(scattering_->meta);
  }
}

CpuSampler CpuSampler::load(const std::filesystem::path& dir, Filtering filtering,
                            TransmittanceFilter transmittance_filter) {
  BakedDirectory baked = load_directory(dir);  // validates, reading each table once
  return CpuSampler(atmosphere::parse_atmosphere_json(baked.manifest.atmosphere_json, (dir / kManifestFile).string()),
                    std::move(baked.transmittance), std::move(baked.scattering), filtering,
                    transmittance_filter);
}

// "Transmittance table": optical depth to the top (sky half) or the ground (ground half);
// "A sampler, step by step" / "Transmittance filtering": cubic from 4 x 4 texels by default,
// or bilinear at u = v_mu(x_mu, size_mu, ground), v = tc(x_r, size_r) (hardware filtering).
std::array<float, 3> CpuSampler::optical_depth(float h, float mu, bool ground) const {
  return optical_depth(h, mu, ground, transmittance_filter_);
}

std::array<float, 3> CpuSampler::optical_depth(float h, float mu, bool ground, TransmittanceFilter filter) const {
  const Table& t = *transmittance_;
  const float R = static_cast<float>(atmosphere_.bottom_radius_m);
  const float H = static_cast<float>(atmosphere_.thickness_m());
  const int w = t.meta.size_mu, hgt = t.meta.size_r, n = w / 2;
  const float x_mu = ground ? sm::skylut_x_mu_ground(R, h, mu) : sm::skylut_x_mu_sky(R, H, h, mu);
  const float x_r = sm::skylut_x_r(R, H, h);
  std::array<float, 3> out{};
  if (filter == TransmittanceFilter::cubic && n >= 4 && hgt >= 4) {
    // "Transmittance filtering": texel-space positions straight from the unit coordinates,
    // x (m - 1) inside the half (offset by the half's first texel) and along the altitude axis.
    const float s_mu = sm::skylut_stencil_position(x_mu, float(ground ? n : 0), float(n));
    const float s_r = sm::skylut_stencil_position(x_r, 0.0f, float(hgt));
    return cubic_optical_depth(s_mu, s_r, ground);
  }
  const float u = sm::skylut_v_mu(x_mu, float(w), ground);
  const float v = sm::skylut_tc_from_unit(x_r, float(hgt));
  int x0, y0;
  float fx, fy;
  locate(u, w, filtering_, x0, fx);
  locate(v, hgt, filtering_, y0, fy);
  for (int c = 0; c < 3; ++c) {
    const float a = (1 - fx) * t.at(x0, y0, c) + fx * t.at(x0 + 1, y0, c);
    const float b = (1 - fx) * t.at(x0, y0 + 1, c) + fx * t.at(x0 + 1, y0 + 1, c);
    out[c] = (1 - fy) * a + fy * b;
  }
  return out;
}

// "Transmittance filtering": 4 x 4 texels, the view stencil inside the ray's half, separable
// cubic Lagrange weights (rows along the view axis first, then along altitude, in this order
// as skylut_optical_depth sums them), optical depth clamped at 0.
std::array<float, 3> CpuSampler::cubic_optical_depth(float s_mu, float s_r, bool ground) const {
  const Table& t = *transmittance_;
  const int n = t.meta.size_mu / 2, hgt = t.meta.size_r, lo = ground ? n : 0;
  s_mu = std::clamp(s_mu, float(lo), float(lo + n - 1));
  s_r = std::clamp(s_r, 0.0f, float(hgt - 1));
  const int i0 = stencil_start(s_mu, lo, n), j0 = stencil_start(s_r, 0, hgt);
  const auto wx = cubic_weights(s_mu - float(i0)), wy = cubic_weights(s_r - float(j0));
  std::array<float, 3> out{};
  for (int c = 0; c < 3; ++c) {
    float sum = 0.0f;
    for (int dy = 0; dy < 4; ++dy) {
      const int y = j0 + dy;
      const float row = wx[0] * t.at(i0, y, c) + wx[1] * t.at(i0 + 1, y, c) + wx[2] * t.at(i0 + 2, y, c) +
                        wx[3] * t.at(i0 + 3, y, c);
      sum += wy[dy] * row;
    }
    out[c] = std::max(sum, 0.0f);
  }
  return out;
}

// "Scattering table" / "Axes": 3D texture (size_nu * size_mu_s, size_mu, size_r), trilinear
// inside one nu slice, nu interpolated by hand between slices k and k + 1; "Domain": the
// altitude and sun axes over the table's domain, a camera outside it clamped to it.
// The components asked for (out[c] for component c, null: not asked), each zero where the
// table lacks it; the coordinates are computed once for all of them.
void CpuSampler::components(float h, float mu, float mu_s, float nu, bool ground, ComponentOut out) const {
  const Table& s = *scattering_;
  const TableMetadata& m = s.meta;
  const bool multiple_axis = out[2] != nullptr;
  const float R = static_cast<float>(atmosphere_.bottom_radius_m);
  const float H = static_cast<float>(atmosphere_.thickness_m());
  const float h_lo = static_cast<float>(m.altitude_min_m), h_hi = static_cast<float>(m.altitude_top_m());
  h = std::clamp(h, h_lo, h_hi);
  const int nr = m.size_r, nmu = m.size_mu, nmus = m.size_mu_s, nnu = m.size_nu;
  const float w_r = sm::skylut_tc_from_unit(sm::skylut_x_r_from_rho_bounds(R, h, rho_bounds_[0], rho_bounds_[1]), float(nr));
  // The multiple component has its own view axis (mapping version 4, dense near the zenith
  // and the nadir).
  const float x_mu = multiple_axis ? (ground ? sm::skylut_x_mu_ground_multiple(R, h, mu)
                                             : sm::skylut_x_mu_sky_multiple(R, H, h, mu))
                     : ground      ? sm::skylut_x_mu_ground(R, h, mu)
                                   : sm::skylut_x_mu_sky(R, H, h, mu);
  const float v_mu = sm::skylut_v_mu(x_mu, float(nmu), ground);
  // Mapping version 2: the sun coordinate is relative to this altitude's horizon; the multiple
  // component's is uniform in mu_s ("Multiple scattering").
  const float x_mus = multiple_axis ? sm::skylut_x_mu_s_multiple(mu_s, multiple_mu_s_[0], multiple_mu_s_[1])
                                    : sm::skylut_x_mu_s_domain(R, H, h, mu_s, sun_crop_[0], sun_crop_[1]);
  const float u_mus = sm::skylut_tc_from_unit(x_mus, float(nmus));
  const float x_nu = sm::skylut_x_nu(mu, mu_s, nu);
  const float k = sm::skylut_nu_slice(x_nu, float(nnu));
  const float f_nu = sm::skylut_nu_fraction(x_nu, float(nnu));

  int y0, z0;
  float fy, fz;
  locate(v_mu, nmu, filtering_, y0, fy);
  locate(w_r, nr, filtering_, z0, fz);
  const int z1 = std::min(z0 + 1, nr - 1);
  const int width = nnu * nmus;
  auto fetch3 = [&](float u, int channel) {
    int x0;
    float fx;
    locate(u, width, filtering_, x0, fx);
    auto texel = [&](int x, int y, int z) { return s.at(x, z * nmu + y, channel); };
    float sum = 0.0f;
    for (int dz = 0; dz < 2; ++dz)
      for (int dy = 0; dy < 2; ++dy) {
        const float wyz = (dz ? fz : 1 - fz) * (dy ? fy : 1 - fy);
        const int z = dz ? z1 : z0;
        sum += wyz * ((1 - fx) * texel(x0, y0 + dy, z) + fx * texel(x0 + 1, y0 + dy, z));
      }
    return sum;
  };
  const float u0 = sm::skylut_scattering_u(k, u_mus, float(nnu), float(nmus));
  const float u1 = sm::skylut_scattering_u(k + 1.0f, u_mus, float(nnu), float(nmus));
  // Texels are ln(S H / d) (scattering scaled to a ray as long as the atmosphere is thick),
  // filtered in the log domain, decoded by skylut_decode_scattering, then multiplied by this
  // ray's length d over H.
  const float length_over_thickness = sm::skylut_ray_length_over_thickness(R, H, h, mu, ground);
  // "Channels": a component the profile left out is absent (its scattering is 0 here).
  for (const auto c : {ScatteringComponent::rayleigh, ScatteringComponent::mie, ScatteringComponent::multiple}) {
    std::array<float, 3>* o = out[static_cast<int>(c)];
    if (!o) continue;
    *o = {};
    if (!holds(m, c)) continue;
    const int first = first_channel(m, c);
    for (int i = 0; i < 3; ++i)
      (*o)[i] = length_over_thickness *
                sm::skylut_decode_scattering((1 - f_nu) * fetch3(u0, first + i) + f_nu * fetch3(u1, first + i));
  }
}

void CpuSampler::scattering(float h, float mu, float mu_s, float nu, bool ground,
                            std::array<float, 3>& rayleigh, std::array<float, 3>& mie) const {
  components(h, mu, mu_s, nu, ground, {&rayleigh, &mie, nullptr});
}

// "Multiple scattering": the multiple component at the camera, for the whole view ray (its
// source lights the planet's shadow too, so there is no shadow-exit step), on its own sun axis.
std::array<float, 3> CpuSampler::multiple_scattering(float h, float mu, float mu_s, float nu, bool ground) const {
  std::array<float, 3> m{};
  if (scattering_) components(h, mu, mu_s, nu, ground, {nullptr, nullptr, &m});
  return m;
}

// "A sampler, step by step": a camera in the planet's shadow sees no single scattering
// before the shadow's exit x, so S(camera -> end) = T(camera, x) S(x -> end), with S(x -> end)
// looked up at x's altitude, zenith cosine and sun cosine (same nu, same half of the view
// axis) and T from the optical depths of the camera and of x along the same ray.
bool CpuSampler::view_ray_scattering(float h, float mu, float mu_s, float nu, bool ground,
                                     std::array<float, 3>& rayleigh, std::array<float, 3>& mie) const {
  const float R = static_cast<float>(atmosphere_.bottom_radius_m);
  const float H = static_cast<float>(atmosphere_.thickness_m());
  const float d = sm::skylut_distance_to_end(R, H, h, mu, ground);  // ray length, m
  // The twilight march where the table cannot resolve the shadow, blended into the table's
  // value at the band's edge (skylut_lit_march_weight).
  const float w = transmittance_ && !sm::skylut_lit_march_needless(R, H, mu_s)
                      ? sm::skylut_lit_march_weight(R, h, mu, mu_s, nu, d, ground)
                      : 0.0f;
  if (w > 0.0f) {
    std::array<float, 3> march_r{}, march_m{};
    lit_march_scattering(h, mu, mu_s, nu, d, ground, march_r, march_m);
    if (w >= 1.0f) {
      rayleigh = march_r;
      mie = march_m;
      return true;
    }
    const bool inside = table_view_ray_scattering(h, mu, mu_s, nu, ground, rayleigh, mie);
    for (int c = 0; c < 3; ++c) {
      rayleigh[c] = w * march_r[c] + (1.0f - w) * rayleigh[c];
      mie[c] = w * march_m[c] + (1.0f - w) * mie[c];
    }
    return inside;
  }
  return table_view_ray_scattering(h, mu, mu_s, nu, ground, rayleigh, mie);
}

bool CpuSampler::table_view_ray_scattering(float h, float mu, float mu_s, float nu, bool ground,
                                           std::array<float, 3>& rayleigh, std::array<float, 3>& mie) const {
  const float R = static_cast<float>(atmosphere_.bottom_radius_m);
  const float H = static_cast<float>(atmosphere_.thickness_m());
  const float d = sm::skylut_distance_to_end(R, H, h, mu, ground);  // ray length, m
  const float t0 = sm::skylut_scattering_start(R, h, mu, mu_s, nu, d);
  if (!(t0 > 0.0f) || !transmittance_) {
    scattering(h, mu, mu_s, nu, ground, rayleigh, mie);
    return true;
  }
  if (t0 >= d) {  // the whole ray is in the shadow
    rayleigh = {};
    mie = {};
    return true;
  }
  const float h_x = std::clamp(sm::skylut_altitude_along_ray(R, h, mu, t0), 0.0f, H);
  const float mu_x = sm::skylut_zenith_cosine_at_distance(R, h, mu, mu, 1.0f, t0);
  const float mu_s_x = sm::skylut_zenith_cosine_at_distance(R, h, mu, mu_s, nu, t0);
  scattering(h_x, mu_x, mu_s_x, nu, ground, rayleigh, mie);
  const auto tau = optical_depth(h, mu, ground), tau_x = optical_depth(h_x, mu_x, ground);
  for (int c = 0; c < 3; ++c) {
    const float t = std::exp(-std::max(tau[c] - tau_x[c], 0.0f));
    rayleigh[c] *= t;
    mie[c] *= t;
  }
  const TableMetadata& m = scattering_->meta;
  // Slack 1e-5 on the cosine: the exit point's float geometry (a few ulps of terms ~1).
  return h_x >= float(m.altitude_min_m) && h_x <= float(m.altitude_top_m()) &&
         mu_s_x >= float(m.mu_s_lo()) - 1e-5f && mu_s_x <= float(m.mu_s_hi()) + 1e-5f;
}

void CpuSampler::lit_march_scattering(float h, float mu, float mu_s, float nu, float d, bool ground,
                                      std::array<float, 3>& rayleigh, std::array<float, 3>& mie) const {
  const float R = static_cast<float>(atmosphere_.bottom_radius_m);
  const float H = static_cast<float>(atmosphere_.thickness_m());
  const TableMetadata* m = scattering_ ? &scattering_->meta : nullptr;
  const bool with_rayleigh = atmosphere_.rayleigh.present && (!m || m->rayleigh);
  const bool with_mie = atmosphere_.mie.present && (!m || m->mie);
  const float inv_h_r = static_cast<float>(atmosphere_.rayleigh.density.inverse_scale_height_per_m());
  const float inv_h_m = static_cast<float>(atmosphere_.mie.density.inverse_scale_height_per_m());
  // Bilinear lookups (one hardware fetch each on a GPU): the march's 64 lookups stay cheap, and
  // its transmittances cancel the same filter's error between the camera and each node.
  const TransmittanceFilter bilinear = TransmittanceFilter::bilinear;
  const auto tau_camera = optical_depth(h, mu, ground, bilinear);
  // S = integral over the lit part of beta_s rho(h_t) T(camera, t) T_sun(t) dt (Nishita et al.
  // 1993), T(camera, t) from the optical depths of the camera and of t along the same ray.
  std::array<float, 3> sum_r{}, sum_m{};
  const float lo = sm::skylut_shadow_bound(R, h, mu, mu_s, nu, false);
  const float hi = sm::skylut_shadow_bound(R, h, mu, mu_s, nu, true);
  for (int k = 0; k < 2; ++k) {
    const float a = sm::skylut_lit_start(lo, hi, d, k);
    const float b = sm::skylut_lit_end(lo, hi, d, k);
    if (!(b > a)) continue;
    for (int sub = 0; sub < SKYLUT_LIT_MARCH_SUBINTERVALS; ++sub)
      for (int i = 0; i < 8; ++i) {
        const float t = sm::skylut_lit_node_distance(a, b, static_cast<float>(sub), i);
        const float w = sm::skylut_lit_node_weight_m(a, b, i);
        const float h_t = std::clamp(sm::skylut_altitude_along_ray(R, h, mu, t), 0.0f, H);
        const float mu_t = sm::skylut_zenith_cosine_at_distance(R, h, mu, mu, 1.0f, t);
        const float mu_s_t = sm::skylut_zenith_cosine_at_distance(R, h, mu, mu_s, nu, t);
        if (sm::skylut_ray_hits_ground(R, h_t, mu_s_t)) continue;  // a node on the shadow's edge
        const auto tau_t = optical_depth(h_t, mu_t, ground, bilinear);
        const auto tau_sun = optical_depth(h_t, mu_s_t, false, bilinear);
        const float rho_r = with_rayleigh ? sm::skylut_density(inv_h_r, h_t) : 0.0f;
        const float rho_m = with_mie ? sm::skylut_density(inv_h_m, h_t) : 0.0f;
        for (int c = 0; c < 3; ++c) {
          const float light = w * std::exp(-std::max(tau_camera[c] - tau_t[c], 0.0f) - tau_sun[c]);
          sum_r[c] += rho_r * light;
          sum_m[c] += rho_m * light;
        }
      }
  }
  for (int c = 0; c < 3; ++c) {
    rayleigh[c] = with_rayleigh ? static_cast<float>(atmosphere_.rayleigh.scattering_per_m[c]) * sum_r[c] : 0.0f;
    mie[c] = with_mie ? static_cast<float>(atmosphere_.mie.scattering_per_m[c]) * sum_m[c] : 0.0f;
  }
}

SampledSky CpuSampler::sample(double altitude_m, double view_zenith_deg, double sun_zenith_deg,
                              double azimuth_deg) const {
  return sample_ray(altitude_m, view_zenith_deg, sun_zenith_deg, azimuth_deg, true);
}

SampledSky CpuSampler::sample_transmittance(double altitude_m, double view_zenith_deg) const {
  return sample_ray(altitude_m, view_zenith_deg, view_zenith_deg, 0.0, false);
}

SampledSky CpuSampler::sample_ray(double altitude_m, double view_zenith_deg, double sun_zenith_deg,
                                  double azimuth_deg, bool with_scattering) const {
  SampledSky out;
  const float R = static_cast<float>(atmosphere_.bottom_radius_m);
  const float H = static_cast<float>(atmosphere_.thickness_m());
  // The cosines an engine gets from float32 direction vectors: correctly rounded to float.
  // (Rounding the angles to float first would add their error, ~1e-7 rad, which a float
  // view vector does not have.)
  const double vz = radians(view_zenith_deg), sz = radians(sun_zenith_deg), az = radians(azimuth_deg);
  float mu = static_cast<float>(std::cos(vz)), mu_s = static_cast<float>(std::cos(sz));
  const float nu = static_cast<float>(std::clamp(
      std::cos(vz) * std::cos(sz) + std::sin(vz) * std::sin(sz) * std::cos(az), -1.0, 1.0));
  float h = static_cast<float>(altitude_m);
  if (h < 0.0f) {  // "Cameras outside the table's domain": below the ground, use h = 0
    h = 0.0f;
    out.altitude_clamped = true;
  }
  // Above the top: enter at the top sphere, or see nothing (inside, these keep the camera's).
  const float entry_m = sm::skylut_entry_distance(R, H, h, mu);
  if (entry_m < 0.0f) {
    out.misses_atmosphere = true;
    return out;
  }
  mu_s = sm::skylut_entry_mu_s(R, h, mu, mu_s, nu, entry_m);
  mu = sm::skylut_entry_mu(R, h, mu, entry_m);
  h = sm::skylut_entry_altitude(H, h);
  out.hits_ground = sm::skylut_ray_hits_ground(R, h, mu);
  if (transmittance_) {
    const auto tau = optical_depth(h, mu, out.hits_ground);
    for (int c = 0; c < 3; ++c) out.transmittance[c] = std::exp(-tau[c]);
  }
  if (scattering_ && with_scattering) {
    out.sun_below_table = mu_s < static_cast<float>(scattering_->meta.mu_s_min);
    // "Domain": report a lookup outside the table's ranges (clamped). Sun cosines compare with
    // 4e-7 of slack: a few float ulps of cos, so a float cosine of a bound is inside.
    const TableMetadata& m = scattering_->meta;
    out.altitude_outside_domain = h < float(m.altitude_min_m) || h > float(m.altitude_top_m());
    out.sun_outside_domain = mu_s < float(m.mu_s_lo()) - 4e-7f || mu_s > float(m.mu_s_hi()) + 4e-7f;
    std::array<float, 3> ray{}, mie{};
    out.shadow_exit_outside_domain = !view_ray_scattering(h, mu, mu_s, nu, out.hits_ground, ray, mie);
    const std::array<float, 3> multiple = multiple_scattering(h, mu, mu_s, nu, out.hits_ground);
    const float p_r = sm::skylut_rayleigh_phase(nu);
    const float g = static_cast<float>(atmosphere_.mie_phase.g);
    const float p_m = atmosphere_.mie_phase.type == atmosphere::PhaseType::cornette_shanks
                          ? sm::skylut_cornette_shanks_phase(g, nu)
                          : sm::skylut_henyey_greenstein_phase(g, nu);
    for (int c = 0; c < 3; ++c) {
      const float e = static_cast<float>(atmosphere_.solar_irradiance[c]);
      out.rayleigh[c] = e * p_r * ray[c];
      out.mie[c] = e * p_m * mie[c];
      out.multiple[c] = e * multiple[c];
      out.radiance[c] = out.rayleigh[c] + out.mie[c] + out.multiple[c];
    }
  }
  return out;
}

}  // namespace skylut::runtime_cpp
