// The numeric rules of the atmosphere format (docs/atmosphere_format.md), applied to the
// struct; the parser calls this too, so a file and a struct built in code obey one rule set.
#include <cmath>
#include <cstddef>
#include <string>
#include <string_view>

#include "messages.hpp"
#include "skylut/atmosphere/atmosphere.hpp"

namespace skylut::atmosphere {
namespace {

using detail::format_number;
using detail::index_path;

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

  void rgb_non_negative(const std::string& path, const Rgb& values, std::string_view unit) const {
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (!(std::isfinite(values[i]) && values[i] >= 0)) {
        out_of_range(index_path(path, i), format_number(values[i]),
                     "finite number >= 0 (" + std::string(unit) + ")");
      }
    }
  }

  void component(const std::string& path, const ScatteringComponent& c) const {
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
    const std::string density = path + ".density";
    switch (c.density.type) {
      case DensityType::exponential:
        positive(density + ".scale_height_m", c.density.scale_height_m, "metres");
        break;
      case DensityType::constant:
        break;  // scale_height_m is not used
      default:
        out_of_range(density + ".type", std::to_string(static_cast<int>(c.density.type)),
                     "\"exponential\", \"constant\"");
    }
  }

  void phase(const MiePhase& p) const {
    if (p.type != PhaseType::cornette_shanks && p.type != PhaseType::henyey_greenstein) {
      out_of_range("mie.phase.type", std::to_string(static_cast<int>(p.type)),
                   "\"cornette-shanks\", \"henyey-greenstein\"");
    }
    // |g| = 1 is a delta function, not a phase function the integrators can sample.
    if (!(std::isfinite(p.g) && p.g > -1 && p.g < 1)) {
      out_of_range("mie.phase.g", format_number(p.g), "-1 < g < 1");
    }
  }

 private:
  std::string_view source_;
};

}  // namespace

void validate_atmosphere(const Atmosphere& a, std::string_view source) {
  const Checker check(source);
  check.positive("bottom_radius_m", a.bottom_radius_m, "metres");
  check.positive("top_radius_m", a.top_radius_m, "metres");
  if (!(a.top_radius_m > a.bottom_radius_m)) {
    check.out_of_range("top_radius_m", format_number(a.top_radius_m),
                       "top_radius_m > bottom_radius_m = " + format_number(a.bottom_radius_m) +
                           " (metres)");
  }
  check.rgb_non_negative("solar_irradiance", a.solar_irradiance, "any unit E");
  check.component("rayleigh", a.rayleigh);
  check.component("mie", a.mie);
  if (a.mie.present) check.phase(a.mie_phase);
}

}  // namespace skylut::atmosphere
