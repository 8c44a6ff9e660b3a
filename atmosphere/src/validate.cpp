// The numeric rules of the atmosphere format (docs/atmosphere_format.md), applied to the
// struct; the parser calls this too, so a file and a struct built in code obey one rule set.
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <string_view>

#include "messages.hpp"
#include "skylut/atmosphere/atmosphere.hpp"

namespace skylut::atmosphere {
namespace {

using detail::format_number;
using detail::index_path;

// The tables are baked and sampled in float32 (24-bit significand, largest finite 2^128), so
// every value must fit float32 arithmetic with headroom; each bound below says which product
// it keeps finite.
//
// Lengths (radii, scale heights) in [2^-60, 2^60] m: r^2 and r / H stay within 2^120, below
// float32's 2^128, and 1 / H stays below 2^60; a length below 2^-60 m squares to a float32
// denormal (or rounds to 0: a 1e-300 m planet becomes 0 and divides by zero).
constexpr double kMinLengthM = 0x1p-60;
constexpr double kMaxLengthM = 0x1p60;
// |g| <= 1 - 2^-16: float32 rounds g to a multiple of 2^-24 near 1, so 1 - g keeps a relative
// error <= 2^-25 / 2^-16 = 2^-9 (the phase peak, proportional to 1 / (1 - g)^2, within 0.4 %);
// g = 0.99999999 would round to 1 and give 0 / 0 at nu = 1.
constexpr double kMaxAbsG = 1.0 - 0x1p-16;
// Brightest phase value at that bound: (1 + g) / (4 pi (1 - g)^2) <= 2^32 / (2 pi) < 2^30 per
// steradian (Henyey-Greenstein and Cornette-Shanks peak alike at nu = 1). Single-scattered
// radiance is at most E times that (the scattered fraction of the beam is <= 1); keeping it
// below 2^128 / 2^24 leaves 2^24 of headroom for sums over up to 2^24 ray-march steps or
// pixels: E <= 2^(128 - 24 - 30) = 2^74.
constexpr double kMaxSolarIrradiance = 0x1p74;
// Optical depth along the longest path in the shell (the chord tangent to the ground,
// 2 sqrt(top^2 - bottom^2)) <= 2^64: finite in float32 with 2^64 of headroom for the kernels'
// products of depth and weights; exp(-tau) is already 0 in float32 beyond tau = 104.
constexpr double kMaxOpticalDepth = 0x1p64;

// Spacing of float32 values at |x| (one unit in the last place).
double float32_spacing(double x) {
  const float f = static_cast<float>(x);
  return static_cast<double>(std::nextafter(f, std::numeric_limits<float>::infinity()) - f);
}

class Checker {
 public:
  explicit Checker(std::string_view source) : source_(source) {}

  // "SOURCE: PATH = VALUE is out of range; allowed: ALLOWED"
  [[noreturn]] void out_of_range(const std::string& path, std::string_view value,
                                 std::string_view allowed) const {
    throw AtmosphereError(std::string(source_) + ": " + path + " = " + std::string(value) +
                          " is out of range; allowed: " + std::string(allowed));
  }

  void positive(const std::string& path, double value, std::string_view unit) const {
    if (!(std::isfinite(value) && value > 0)) {
      out_of_range(path, format_number(value), "finite number > 0 (" + std::string(unit) + ")");
    }
  }

  void length(const std::string& path, double value) const {
    positive(path, value, "metres");
    if (!(value >= kMinLengthM && value <= kMaxLengthM)) {
      out_of_range(path, format_number(value),
                   "2^-60 <= metres <= 2^60 (" + format_number(kMinLengthM) + " to " +
                       format_number(kMaxLengthM) +
                       "; squares and ratios of lengths must fit float32 arithmetic)");
    }
  }

  void rgb_non_negative(const std::string& path, const Rgb& values, std::string_view unit) const {
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (!(std::isfinite(values[i]) && values[i] >= 0)) {
        out_of_range(index_path(path, i), format_number(values[i]),
                     "finite number >= 0 (" + std::string(unit) + ")");
      }
    }
  }

  void rgb_at_most(const std::string& path, const Rgb& values, double limit,
                   std::string_view why) const {
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (values[i] > limit) {
        out_of_range(index_path(path, i), format_number(values[i]),
                     "<= " + format_number(limit) + " (" + std::string(why) + ")");
      }
    }
  }

  // `chord_m`: the longest path through the shell, which bounds every optical depth.
  void component(const std::string& path, const ScatteringComponent& c, double chord_m) const {
    if (!c.present) return;  // an omitted component is never used
    rgb_non_negative(path + ".scattering_per_m", c.scattering_per_m, "per metre");
    for (std::size_t i = 0; i < 3; ++i) {
      const double extinction = c.extinction_per_m[i];
      const double scattering = c.scattering_per_m[i];
      // extinction = scattering + absorption, and absorption cannot be negative.
      if (!(std::isfinite(extinction) && extinction >= scattering)) {
        out_of_range(index_path(path + ".extinction_per_m", i), format_number(extinction),
                     "finite number >= " + index_path(path + ".scattering_per_m", i) + " = " +
                         format_number(scattering) + " (extinction = scattering + absorption)");
      }
    }
    rgb_at_most(path + ".extinction_per_m", c.extinction_per_m, kMaxOpticalDepth / chord_m,
                "per metre: optical depth <= 2^64 along the longest chord of the shell, " +
                    format_number(chord_m) + " m, so that it stays finite in float32");
    const std::string density = path + ".density";
    switch (c.density.type) {
      case DensityType::exponential:
        length(density + ".scale_height_m", c.density.scale_height_m);
        break;
      case DensityType::constant:
        break;  // scale_height_m is not used
      case DensityType::tent:  // the parser refuses it; a struct built in code is refused here
        out_of_range(density + ".type", "\"tent\"",
                     "\"exponential\", \"constant\" (a tent profile is allowed in "
                     "absorption.density only)");
      default:
        out_of_range(density + ".type", std::to_string(static_cast<int>(c.density.type)),
                     "\"exponential\", \"constant\"");
    }
  }

  // An absorbing-only layer: extinction >= 0 with the same float32 bound as the scatterers'.
  void absorption(const AbsorptionComponent& c, double chord_m) const {
    if (!c.present) return;
    rgb_non_negative("absorption.extinction_per_m", c.extinction_per_m, "per metre");
    rgb_at_most("absorption.extinction_per_m", c.extinction_per_m, kMaxOpticalDepth / chord_m,
                "per metre: optical depth <= 2^64 along the longest chord of the shell, " +
                    format_number(chord_m) + " m, so that it stays finite in float32");
    const std::string density = "absorption.density";
    switch (c.density.type) {
      case DensityType::exponential:
        length(density + ".scale_height_m", c.density.scale_height_m);
        break;
      case DensityType::constant:
        break;
      case DensityType::tent: {
        const double center = c.density.center_altitude_m;
        if (!(std::isfinite(center) && std::abs(center) <= kMaxLengthM)) {
          out_of_range(density + ".center_altitude_m", format_number(center),
                       "finite number of metres, |center_altitude_m| <= 2^60 (" +
                           format_number(kMaxLengthM) + ")");
        }
        length(density + ".half_width_m", c.density.half_width_m);
        break;
      }
      default:
        out_of_range(density + ".type", std::to_string(static_cast<int>(c.density.type)),
                     "\"exponential\", \"constant\", \"tent\"");
    }
  }

  void albedo(const Rgb& values) const {
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (!(std::isfinite(values[i]) && values[i] >= 0 && values[i] <= 1)) {
        out_of_range(index_path("ground_albedo", i), format_number(values[i]),
                     "0 <= ground_albedo <= 1 (Lambertian reflectance, dimensionless)");
      }
    }
  }

  void phase(const MiePhase& p) const {
    if (p.type != PhaseType::cornette_shanks && p.type != PhaseType::henyey_greenstein) {
      out_of_range("mie.phase.type", std::to_string(static_cast<int>(p.type)),
                   "\"cornette-shanks\", \"henyey-greenstein\"");
    }
    // |g| = 1 is a delta function, not a phase function the integrators can sample.
    // Beyond |g| = 1 - 2^-16 float32 no longer holds 1 - g (see kMaxAbsG).
    if (!(std::isfinite(p.g) && std::abs(p.g) <= kMaxAbsG)) {
      out_of_range("mie.phase.g", format_number(p.g),
                   "-1 < g < 1 and |g| <= 1 - 2^-16 = " + format_number(kMaxAbsG) +
                       " (so that float32 resolves 1 - g)");
    }
  }

 private:
  std::string_view source_;
};

}  // namespace

void validate_atmosphere(const Atmosphere& a, std::string_view source) {
  const Checker check(source);
  check.length("bottom_radius_m", a.bottom_radius_m);
  check.length("top_radius_m", a.top_radius_m);
  if (!(a.top_radius_m > a.bottom_radius_m)) {
    check.out_of_range("top_radius_m", format_number(a.top_radius_m),
                       "top_radius_m > bottom_radius_m = " + format_number(a.bottom_radius_m) +
                           " (metres)");
  }
  // The kernels hold radii in float32: a shell thinner than the float32 spacing at its top
  // has no altitude between ground and top (a 1e20 m planet: spacing 8.8e12 m).
  const double spacing_m = float32_spacing(a.top_radius_m);
  if (!(a.thickness_m() > spacing_m)) {
    check.out_of_range("top_radius_m", format_number(a.top_radius_m),
                       "top_radius_m - bottom_radius_m > " + format_number(spacing_m) +
                           " m, the float32 spacing of radii at top_radius_m (float32 "
                           "precision cannot resolve a thinner atmosphere at this radius)");
  }
  check.rgb_non_negative("solar_irradiance", a.solar_irradiance, "any unit E");
  check.rgb_at_most("solar_irradiance", a.solar_irradiance, kMaxSolarIrradiance,
                    "2^74, so that E times the brightest phase value (< 2^30 per steradian) "
                    "fits float32 with 2^24 of headroom");
  // Longest chord: tangent to the ground, 2 sqrt(top^2 - bottom^2) (Pythagoras).
  const double chord_m = 2.0 * std::sqrt((a.top_radius_m - a.bottom_radius_m) *
                                         (a.top_radius_m + a.bottom_radius_m));
  check.component("rayleigh", a.rayleigh, chord_m);
  check.component("mie", a.mie, chord_m);
  if (a.mie.present) check.phase(a.mie_phase);
  check.absorption(a.absorption, chord_m);
  check.albedo(a.ground_albedo);
}

}  // namespace skylut::atmosphere
