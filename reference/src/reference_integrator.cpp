// Reference single scattering (Nishita et al. 1993):
//   L_i(c) = E(c) P_i(nu) beta_s,i(c) * integral over the lit part of the view ray of
//            rho_i(h(t)) exp(-tau_c(camera -> X(t)) - tau_c(X(t) -> sun)) dt,  i in {R, M},
// with tau_c = sum_j beta_e,j(c) D_j and D_j the column density of component j (Rayleigh,
// Mie and the absorbing layer, which only attenuates: Bruneton 2017's ozone).
// Both inner column densities are adaptive integrals themselves; their absolute error in tau
// is budgeted (kInnerShare of the tolerance each) and added to the reported error estimate,
// because an error delta in tau is a relative error delta in exp(-tau).
// Geometry, splitting and error budget: docs/reference.md.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "skylut/reference/quadrature.hpp"
#include "skylut/reference/reference.hpp"
#include "skylut_math/shared_math.hpp"

namespace skylut::reference {
namespace {

namespace sm = shared_math::f64;
using quadrature::Vec;

// Share of the requested tolerance given to each inner column-density integral (absolute error
// in optical depth). Up to two of them enter every outer integrand value (camera -> X and
// X -> sun), so the inner integrals use at most 2 * 0.02 = 4 % of the budget; the outer
// integral gets kOuterShare. Tight inner integrals are cheap (Gauss converges spectrally on
// them), and they keep the outer Kronrod estimate from seeing inner noise.
constexpr double kInnerShare = 0.02;
constexpr double kOuterShare = 0.9;
// Below this relative error a double integral is at its roundoff floor.
constexpr double kRoundoffRelative = 1e-14;
constexpr int kMaxOuterIntervals = 4000;
constexpr int kMaxInnerIntervals = 1000;

double radians(double deg) { return deg * (std::numbers::pi / 180.0); }

double max_component(const atmosphere::Rgb& v) { return std::max({v[0], v[1], v[2]}); }

// Relative error bound of a value with absolute error `err` (0 / 0 is 0: an exact zero).
double relative(double err, double value) {
  if (err == 0.0) return 0.0;
  return value != 0.0 ? err / std::abs(value) : std::numeric_limits<double>::infinity();
}

void require_range(const char* field, double value, double lo, double hi) {
  if (!std::isfinite(value) || value < lo || value > hi) {
    std::ostringstream msg;
    msg.precision(17);
    msg << field << " = " << value << " is out of range; allowed: " << lo << " <= " << field
        << " <= " << hi;
    throw std::invalid_argument(msg.str());
  }
}

}  // namespace

void validate_geometry(const Geometry& g) {
  if (!std::isfinite(g.altitude_m)) {
    std::ostringstream msg;
    msg << "altitude_m = " << g.altitude_m << " is not a finite number";
    throw std::invalid_argument(msg.str());
  }
  require_range("view_zenith_deg", g.view_zenith_deg, 0.0, 180.0);
  require_range("sun_zenith_deg", g.sun_zenith_deg, 0.0, 180.0);
  require_range("azimuth_deg", g.azimuth_deg, -360.0, 360.0);
}

double view_sun_cosine(const Geometry& g) {
  const double vz = radians(g.view_zenith_deg), sz = radians(g.sun_zenith_deg);
  const double nu = std::cos(vz) * std::cos(sz) +
                    std::sin(vz) * std::sin(sz) * std::cos(radians(g.azimuth_deg));
  return std::clamp(nu, -1.0, 1.0);
}

ReferenceIntegrator::ReferenceIntegrator(const atmosphere::Atmosphere& atmosphere, ReferenceOptions options)
    : atmosphere_(atmosphere), options_(options) {
  atmosphere::validate_atmosphere(atmosphere_, atmosphere_.name.empty() ? "atmosphere" : atmosphere_.name);
  require_range("tolerance", options_.tolerance, 1e-12, 0.1);
  inv_scale_height_rayleigh_ = atmosphere_.rayleigh.density.inverse_scale_height_per_m();
  inv_scale_height_mie_ = atmosphere_.mie.density.inverse_scale_height_per_m();
  const atmosphere::DensityProfile& layer = atmosphere_.absorption.density;
  absorption_inv_scale_height_per_m_ = layer.inverse_scale_height_per_m();
  absorption_tent_center_m_ = layer.tent_center_altitude_m();
  absorption_tent_inv_half_width_per_m_ = layer.tent_inverse_half_width_per_m();
  // |delta tau| = beta_e * |delta D| <= kInnerShare * tolerance for the largest channel.
  auto budget = [&](const atmosphere::ScatteringComponent& c) {
    const double beta = c.present ? max_component(c.extinction_per_m) : 0.0;
    return beta > 0.0 ? kInnerShare * options_.tolerance / beta
                      : std::numeric_limits<double>::infinity();
  };
  inner_abs_tol_rayleigh_m_ = budget(atmosphere_.rayleigh);
  inner_abs_tol_mie_m_ = budget(atmosphere_.mie);
  const double beta_a =
      atmosphere_.absorption.present ? max_component(atmosphere_.absorption.extinction_per_m) : 0.0;
  inner_abs_tol_absorption_m_ = beta_a > 0.0 ? kInnerShare * options_.tolerance / beta_a
                                             : std::numeric_limits<double>::infinity();
}

double ReferenceIntegrator::absorption_density(double altitude_m) const {
  return sm::skylut_profile_density(absorption_inv_scale_height_per_m_, absorption_tent_center_m_,
                                    absorption_tent_inv_half_width_per_m_, altitude_m);
}

void ReferenceIntegrator::add_kink_cuts(double altitude_m, double mu, double length_m,
                                        std::vector<double>& cuts) const {
  if (!atmosphere_.absorption.present) return;
  const double R = atmosphere_.bottom_radius_m;
  for (double a : atmosphere_.absorption.density.kink_altitudes_m()) {
    for (bool far : {false, true}) {
      const double t = sm::skylut_distance_to_altitude(R, altitude_m, mu, a, far);
      if (t > 0.0 && t < length_m) cuts.push_back(t);
    }
  }
}

ColumnDensity ReferenceIntegrator::column_density(double altitude_m, double mu, double length_m,
                                                  double abs_tolerance_m) const {
  ColumnDensity out;
  if (!(length_m > 0.0)) return out;
  const double R = atmosphere_.bottom_radius_m;
  const bool layer = atmosphere_.absorption.present;
  auto density = [&](double t) -> Vec<3> {
    const double h = sm::skylut_altitude_along_ray(R, altitude_m, mu, t);
    return {sm::skylut_density(inv_scale_height_rayleigh_, h),
            sm::skylut_density(inv_scale_height_mie_, h), layer ? absorption_density(h) : 0.0};
  };
  // The density peaks where the ray is lowest (its perigee, t = -r mu): split there, and
  // where the absorbing layer's profile has a kink (Gauss rules lose their order across one).
  std::vector<double> cuts{0.0, length_m};
  const double t_perigee = sm::skylut_perigee_distance(R + altitude_m, mu);
  if (t_perigee > 0.0 && t_perigee < length_m) cuts.push_back(t_perigee);
  add_kink_cuts(altitude_m, mu, length_m, cuts);
  std::sort(cuts.begin(), cuts.end());
  std::vector<std::pair<double, double>> intervals;
  for (std::size_t i = 0; i + 1 < cuts.size(); ++i)
    if (cuts[i + 1] > cuts[i]) intervals.emplace_back(cuts[i], cuts[i + 1]);
  quadrature::Tolerance<3> tol;
  tol.relative = kRoundoffRelative;
  tol.absolute = {abs_tolerance_m > 0.0 ? abs_tolerance_m : inner_abs_tol_rayleigh_m_,
                  abs_tolerance_m > 0.0 ? abs_tolerance_m : inner_abs_tol_mie_m_,
                  abs_tolerance_m > 0.0 ? abs_tolerance_m : inner_abs_tol_absorption_m_};
  // A component that does not exist never limits the integration.
  if (!atmosphere_.rayleigh.present) tol.absolute[0] = std::numeric_limits<double>::infinity();
  if (!atmosphere_.mie.present) tol.absolute[1] = std::numeric_limits<double>::infinity();
  if (!layer) tol.absolute[2] = std::numeric_limits<double>::infinity();
  tol.max_intervals = kMaxInnerIntervals;
  const auto r = quadrature::integrate<3>(density, intervals, tol);
  out.rayleigh_m = r.value[0];
  out.mie_m = r.value[1];
  out.abs_error_rayleigh_m = r.error[0];
  out.abs_error_mie_m = r.error[1];
  out.evaluations = r.evaluations;
  out.absorption_m = r.value[2];
  out.abs_error_absorption_m = r.error[2];
  return out;
}

namespace {
// Optical depth per channel and its absolute error bound.
struct OpticalDepth {
  atmosphere::Rgb tau{};
  double abs_error = 0.0;  // max over channels
};

OpticalDepth optical_depth(const atmosphere::Atmosphere& a, const ColumnDensity& d) {
  OpticalDepth od;
  for (int c = 0; c < 3; ++c) {
    const double br = a.rayleigh.present ? a.rayleigh.extinction_per_m[c] : 0.0;
    const double bm = a.mie.present ? a.mie.extinction_per_m[c] : 0.0;
    const double ba = a.absorption.present ? a.absorption.extinction_per_m[c] : 0.0;
    od.tau[c] = br * d.rayleigh_m + bm * d.mie_m + ba * d.absorption_m;
    od.abs_error = std::max(od.abs_error, br * d.abs_error_rayleigh_m + bm * d.abs_error_mie_m +
                                              ba * d.abs_error_absorption_m);
  }
  return od;
}
}  // namespace

atmosphere::Rgb ReferenceIntegrator::transmittance(double altitude_m, double mu, double length_m) const {
  const OpticalDepth od = optical_depth(atmosphere_, column_density(altitude_m, mu, length_m));
  return {std::exp(-od.tau[0]), std::exp(-od.tau[1]), std::exp(-od.tau[2])};
}

SkySample ReferenceIntegrator::evaluate(const Geometry& g) const {
  validate_geometry(g);
  const atmosphere::Atmosphere& atm = atmosphere_;
  const double R = atm.bottom_radius_m;
  const double H = atm.thickness_m();
  SkySample out;

  double h = g.altitude_m;
  if (h < 0.0) {  // documented: a camera under the ground is moved to the ground
    h = 0.0;
    out.altitude_clamped = true;
  }
  const double nu = view_sun_cosine(g);
  double mu = std::cos(radians(g.view_zenith_deg));
  double mu_s = std::cos(radians(g.sun_zenith_deg));

  // Camera above the atmosphere: start at the entry point, or see nothing (T = 1, L = 0);
  // inside it the shared entry functions keep the camera's own values.
  const double entry_m = sm::skylut_entry_distance(R, H, h, mu);
  if (entry_m < 0.0) {
    out.misses_atmosphere = true;
    return out;
  }
  mu_s = sm::skylut_entry_mu_s(R, h, mu, mu_s, nu, entry_m);
  mu = sm::skylut_entry_mu(R, h, mu, entry_m);
  h = sm::skylut_entry_altitude(H, h);
  const double r0 = R + h;

  out.hits_ground = sm::skylut_ray_hits_ground(R, h, mu);
  const double t_end = out.hits_ground ? sm::skylut_distance_to_ground(R, h, mu)
                                       : sm::skylut_distance_to_top(R, H, h, mu);

  // Transmittance camera -> end of ray.
  const ColumnDensity view_column = column_density(h, mu, t_end);
  const OpticalDepth od_view = optical_depth(atm, view_column);
  for (int c = 0; c < 3; ++c) out.transmittance[c] = std::exp(-od_view.tau[c]);
  double error = od_view.abs_error;  // relative error of exp(-tau) = absolute error of tau
  const long od_view_evaluations = view_column.evaluations;

  // Kinks of the integrand: the ends of the planet's shadow (shared math, the same interval
  // the generator cuts at), and the perigee, which is no kink but where the density peaks.
  std::vector<double> cuts{0.0, t_end};
  const double t_perigee = sm::skylut_perigee_distance(r0, mu);
  if (t_perigee > 0.0 && t_perigee < t_end) cuts.push_back(t_perigee);
  add_kink_cuts(h, mu, t_end, cuts);  // the camera -> X column's second derivative jumps there
  const double shadow_lo = sm::skylut_shadow_bound(R, h, mu, mu_s, nu, false);
  const double shadow_hi = sm::skylut_shadow_bound(R, h, mu, mu_s, nu, true);
  for (double t : {shadow_lo, shadow_hi})
    if (shadow_hi > shadow_lo && t > 0.0 && t < t_end) cuts.push_back(t);
  std::sort(cuts.begin(), cuts.end());
  std::vector<std::pair<double, double>> lit;
  for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
    const double a = cuts[i], b = cuts[i + 1], mid = 0.5 * (a + b);
    // Each piece is lit or shadowed as a whole, decided at its middle (no node near the
    // boundary can be misclassified by rounding); shadow contributes nothing.
    if (b > a && !(mid > shadow_lo && mid < shadow_hi)) lit.emplace_back(a, b);
  }

  double inner_error = 0.0;  // largest absolute tau error of any integrand evaluation
  long inner_evaluations = 0;
  auto integrand = [&](double t) -> Vec<6> {
    const double r_t = sm::skylut_radius_along_ray(R, h, mu, t);
    const double h_t = std::clamp(sm::skylut_altitude_along_ray(R, h, mu, t), 0.0, H);
    const double mu_sun = sm::skylut_zenith_cosine_along_ray(r0, mu_s, nu, t, r_t);
    const ColumnDensity to_camera = column_density(h, mu, t);
    const ColumnDensity to_sun =
        column_density(h_t, mu_sun, sm::skylut_distance_to_top(R, H, h_t, mu_sun));
    const ColumnDensity sum{to_camera.rayleigh_m + to_sun.rayleigh_m,
                            to_camera.mie_m + to_sun.mie_m,
                            to_camera.abs_error_rayleigh_m + to_sun.abs_error_rayleigh_m,
                            to_camera.abs_error_mie_m + to_sun.abs_error_mie_m,
                            to_camera.evaluations + to_sun.evaluations,
                            to_camera.absorption_m + to_sun.absorption_m,
                            to_camera.abs_error_absorption_m + to_sun.abs_error_absorption_m};
    const OpticalDepth od = optical_depth(atm, sum);
    inner_error = std::max(inner_error, od.abs_error);
    inner_evaluations += sum.evaluations;
    const double rho_r = sm::skylut_density(inv_scale_height_rayleigh_, h_t);
    const double rho_m = sm::skylut_density(inv_scale_height_mie_, h_t);
    Vec<6> y;
    for (int c = 0; c < 3; ++c) {
      const double transmit = std::exp(-od.tau[c]);
      y[c] = rho_r * transmit;
      y[3 + c] = rho_m * transmit;
    }
    return y;
  };

  quadrature::Tolerance<6> tol;
  tol.relative = std::max(kOuterShare * options_.tolerance, kRoundoffRelative);
  tol.absolute.fill(0.0);
  tol.max_intervals = kMaxOuterIntervals;
  const auto res = quadrature::integrate<6>(integrand, lit, tol);
  out.converged = res.converged;
  out.evaluations = res.evaluations + inner_evaluations + od_view_evaluations;

  const double phase_r = sm::skylut_rayleigh_phase(nu);
  const double phase_m = atm.mie_phase.type == atmosphere::PhaseType::cornette_shanks
                             ? sm::skylut_cornette_shanks_phase(atm.mie_phase.g, nu)
                             : sm::skylut_henyey_greenstein_phase(atm.mie_phase.g, nu);
  double outer_error = 0.0;
  for (int c = 0; c < 3; ++c) {
    const double kr = atm.rayleigh.present ? atm.rayleigh.scattering_per_m[c] : 0.0;
    const double km = atm.mie.present ? atm.mie.scattering_per_m[c] : 0.0;
    out.rayleigh[c] = atm.solar_irradiance[c] * phase_r * kr * res.value[c];
    out.mie[c] = atm.solar_irradiance[c] * phase_m * km * res.value[3 + c];
    out.radiance[c] = out.rayleigh[c] + out.mie[c];
    if (kr > 0.0) outer_error = std::max(outer_error, relative(res.error[c], res.value[c]));
    if (km > 0.0) outer_error = std::max(outer_error, relative(res.error[3 + c], res.value[3 + c]));
  }
  // A relative error bound on each integral holds for each product and for their sum.
  out.error_estimate = std::max(error, outer_error + inner_error);
  return out;
}

}  // namespace skylut::reference
