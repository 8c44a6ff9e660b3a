// The atmosphere description: a spherical planet with a shell of air holding Rayleigh and Mie
// scatterers. This is the in-memory form of the public JSON format (docs/atmosphere_format.md);
// every length is in metres, every coefficient per metre.
#pragma once

#include <array>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace skylut::atmosphere {

// One value per colour channel (r, g, b).
using Rgb = std::array<double, 3>;

enum class DensityType {
  exponential,  // rho(h) = exp(-h / scale_height_m)   (Nishita et al. 1993)
  constant,     // rho(h) = 1 everywhere in the shell
};

// Relative number density of a scatterer as a function of altitude, dimensionless, 1 at the
// ground. Scattering and extinction coefficients are multiplied by it.
struct DensityProfile {
  DensityType type = DensityType::exponential;
  double scale_height_m = 8000.0;  // used by `exponential` only

  // 1/H in 1/m, 0 for `constant`: rho(h) = exp(-h * inverse_scale_height_per_m()) covers both
  // types, which is the form the shared math and the kernels use.
  double inverse_scale_height_per_m() const {
    return type == DensityType::exponential ? 1.0 / scale_height_m : 0.0;
  }

  bool operator==(const DensityProfile&) const = default;
};

enum class PhaseType {
  cornette_shanks,    // Cornette & Shanks 1992
  henyey_greenstein,  // Henyey & Greenstein 1941
};

struct MiePhase {
  PhaseType type = PhaseType::cornette_shanks;
  double g = 0.8;  // asymmetry parameter, |g| < 1

  bool operator==(const MiePhase&) const = default;
};

// A scatterer. `present == false` means the component was omitted: no scattering and no
// extinction from it.
struct ScatteringComponent {
  bool present = false;
  Rgb scattering_per_m{};  // beta_s at the ground (density 1), 1/m
  Rgb extinction_per_m{};  // beta_e = beta_s + absorption at the ground, 1/m; >= scattering
  DensityProfile density{};

  bool operator==(const ScatteringComponent&) const = default;
};

struct Atmosphere {
  std::string name;                 // optional, informational
  std::string description;          // optional, informational
  double bottom_radius_m = 0.0;     // planet (ground) radius, m
  double top_radius_m = 0.0;        // outer edge of the atmosphere, m; > bottom_radius_m
  Rgb solar_irradiance{1, 1, 1};    // irradiance at the top of the atmosphere, any unit E;
                                    // radiance comes out in E per steradian
  ScatteringComponent rayleigh{};   // phase: Rayleigh, 3/(16 pi) (1 + nu^2)
  ScatteringComponent mie{};
  MiePhase mie_phase{};

  double thickness_m() const { return top_radius_m - bottom_radius_m; }

  // Field-by-field (exact double comparison): what the JSON round trip promises.
  bool operator==(const Atmosphere&) const = default;
};

// Thrown for every invalid atmosphere: the message names the source (file or preset), the
// field (as a JSON path such as `mie.phase.g`), the offending value and the allowed range.
class AtmosphereError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Parses and validates a JSON atmosphere. `source` names the text in messages (a file path,
// "preset 'earth'", "<stdin>"). Throws AtmosphereError.
Atmosphere parse_atmosphere_json(std::string_view json_text, std::string_view source);

// Reads a file and parses it; a missing or unreadable file is an AtmosphereError too.
Atmosphere load_atmosphere_file(const std::filesystem::path& path);

// Checks the invariants of an Atmosphere built in code (the same rules the parser applies).
void validate_atmosphere(const Atmosphere& atmosphere, std::string_view source);

// Canonical JSON text (2-space indent, every field explicit, ends with a newline).
// parse(to_json(a)) == a, and to_json(parse(to_json(a))) == to_json(a) byte for byte. Fields
// the format cannot hold are not written: omitted components and, when `mie` is absent,
// mie_phase come back as defaults; so does scale_height_m of a `constant` density.
// Throws AtmosphereError if `atmosphere` fails validate_atmosphere (NaN would not round-trip).
std::string atmosphere_to_json(const Atmosphere& atmosphere);

// Embedded presets: `earth` (Hillaire 2020 / Bruneton 2017) and `seed` (the student project).
std::vector<std::string> preset_names();
// The preset's JSON text exactly as embedded (atmosphere/presets/NAME.json).
const std::string& preset_json(std::string_view name);  // throws AtmosphereError if unknown
Atmosphere preset_atmosphere(std::string_view name);      // throws AtmosphereError if unknown

}  // namespace skylut::atmosphere
