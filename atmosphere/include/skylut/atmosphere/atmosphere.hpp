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
  tent,         // rho(h) = max(0, 1 - |h - center| / half_width) (Bruneton 2017's ozone layer);
                // allowed for `absorption` only
};

// Relative number density of a scatterer as a function of altitude, dimensionless, 1 at the
// ground (exponential, constant) or at the centre (tent). Coefficients are multiplied by it.
struct DensityProfile {
  DensityType type = DensityType::exponential;
  double scale_height_m = 8000.0;        // used by `exponential` only
  double center_altitude_m = 25000.0;    // used by `tent` only: altitude of the peak, m
  double half_width_m = 15000.0;         // used by `tent` only: peak to zero, m

  // 1/H in 1/m, 0 for `constant` and `tent`. With the two tent values below,
  // rho(h) = exp(-h / H) * clamp(1 - |h - c| / w, 0, 1) covers every type
  // (shared_math's skylut_profile_density), which is the form the kernels use.
  double inverse_scale_height_per_m() const {
    return type == DensityType::exponential ? 1.0 / scale_height_m : 0.0;
  }
  // The tent's centre c, m (0 unless `tent`).
  double tent_center_altitude_m() const { return type == DensityType::tent ? center_altitude_m : 0.0; }
  // 1/w in 1/m, 0 unless `tent` (then the tent factor is 1 everywhere).
  double tent_inverse_half_width_per_m() const {
    return type == DensityType::tent ? 1.0 / half_width_m : 0.0;
  }
  // Altitudes (m) where rho has a kink (the tent's lower foot, peak and upper foot), where a
  // quadrature must cut its interval; none for the smooth types.
  std::vector<double> kink_altitudes_m() const {
    if (type != DensityType::tent) return {};
    return {center_altitude_m - half_width_m, center_altitude_m, center_altitude_m + half_width_m};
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

// An absorbing-only component (ozone): extinction without scattering. `present == false`
// means the file has no `absorption`.
struct AbsorptionComponent {
  bool present = false;
  Rgb extinction_per_m{};  // absorption coefficient at density 1, 1/m
  DensityProfile density{DensityType::tent};

  bool operator==(const AbsorptionComponent&) const = default;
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
  AbsorptionComponent absorption{};  // e.g. ozone (Bruneton 2017, Hillaire 2020)
  Rgb ground_albedo{0, 0, 0};        // Lambertian ground reflectance, dimensionless, [0, 1]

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

// Embedded presets: `earth` (Hillaire 2020 / Bruneton 2017, with ozone and a ground albedo),
// `earth-single` (the same air without ozone and ground) and `seed` (the student project).
std::vector<std::string> preset_names();
// The preset's JSON text exactly as embedded (atmosphere/presets/NAME.json).
const std::string& preset_json(std::string_view name);  // throws AtmosphereError if unknown
Atmosphere preset_atmosphere(std::string_view name);      // throws AtmosphereError if unknown

}  // namespace skylut::atmosphere
