#include "skylut/scene_profiles/scene_profile.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include <nlohmann/json.hpp>

#include "skylut/atmosphere/text_file.hpp"

namespace skylut::scene_profiles {
using namespace lut_formats;  // the table files and their metadata
namespace {
using nlohmann::ordered_json;

std::string number(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

std::string range_text(const Range& r) {
  return r.fixed() ? number(r.min) : "[" + number(r.min) + ", " + number(r.max) + "]";
}

[[noreturn]] void fail(std::string_view source, const std::string& what) {
  throw ProfileError(std::string(source) + ": " + what);
}

// The largest sun zenith angle above the geometric horizon of altitude h, deg:
// 90 + acos(R / (R + h)) (the horizon's dip below the horizontal).
double horizon_zenith_deg(double bottom_radius_m, double altitude_m) {
  return 90.0 + std::acos(bottom_radius_m / (bottom_radius_m + altitude_m)) * 180.0 / std::numbers::pi;
}

Range parse_range(const ordered_json& v, std::string_view source, const char* field) {
  auto finite = [&](const ordered_json& x) {
    if (!x.is_number() || !std::isfinite(x.get<double>()))
      fail(source, std::string(field) + ": " + x.dump() + "; expected a finite number");
    return x.get<double>();
  };
  if (v.is_number()) {
    const double x = finite(v);
    return {x, x};
  }
  if (v.is_array() && v.size() == 2) return {finite(v[0]), finite(v[1])};
  fail(source, std::string(field) + ": " + v.dump() +
                   "; expected a number (one fixed value) or [min, max]");
}

ordered_json range_json(const Range& r) {
  return r.fixed() ? ordered_json(r.min) : ordered_json::array({r.min, r.max});
}

struct SizeField {
  const char* key;
  int SceneProfile::*member;
};
constexpr SizeField kSizes[] = {
    {"transmittance_mu", &SceneProfile::transmittance_size_mu},
    {"transmittance_r", &SceneProfile::transmittance_size_r},
    {"scattering_r", &SceneProfile::scattering_size_r},
    {"scattering_mu", &SceneProfile::scattering_size_mu},
    {"scattering_mu_s", &SceneProfile::scattering_size_mu_s},
    {"scattering_nu", &SceneProfile::scattering_size_nu},
};
}  // namespace

Range SceneProfile::altitudes(const atmosphere::Atmosphere& atmosphere) const {
  return altitude_m ? *altitude_m : Range{0.0, atmosphere.thickness_m()};
}

bool SceneProfile::full_domain(const atmosphere::Atmosphere& atmosphere) const {
  const Range h = altitudes(atmosphere);
  return h.min == 0.0 && h.max == atmosphere.thickness_m() && sun_zenith_deg.min == 0.0 &&
         sun_zenith_deg.max == 180.0;
}

std::vector<std::string> builtin_profile_names() {
  return {"full", "ground", "flight", "space", "static-noon", "no-mie", "transmittance-only"};
}

SceneProfile builtin_profile(std::string_view name) {
  SceneProfile p;
  p.name = std::string(name);
  if (name == "full") {
    p.description = "Every camera altitude and sun angle, Rayleigh and Mie (the default tables)";
  } else if (name == "space") {
    p.description = "Everything, for cameras anywhere: on the ground, in the air, in orbit";
  } else if (name == "ground") {
    // Sizes measured (docs/benchmarks.md "Scene profiles"): 8 altitude texels over 0-2 km
    // resolve more finely than the full table's ~5.5 there; 36 sun texels instead of 40
    // cost nothing measurable here. 5.1x fewer bytes, lower median, p99 and max error.
    p.description = "Cameras from the ground to 2 km, the sun above the horizon";
    p.altitude_m = Range{0.0, 2000.0};
    p.sun_zenith_deg = {0.0, 90.0};
    p.camera_leaves_atmosphere = false;
    p.scattering_size_r = 8;
    p.scattering_size_mu_s = 36;
  } else if (name == "flight") {
    p.description = "Cameras from the ground to 15 km (aircraft), the sun above the horizon";
    p.altitude_m = Range{0.0, 15000.0};
    p.sun_zenith_deg = {0.0, 90.0};
    p.camera_leaves_atmosphere = false;
    // 18 altitude texels over 0-15 km, where the full table has ~15: with 14 the profile read
    // higher errors than the full table there (p99 0.56 % against 0.44 %), with 18 lower
    // (0.33 %; docs/benchmarks.md "Scene profiles").
    p.scattering_size_r = 18;
    p.scattering_size_mu_s = 36;
  } else if (name == "static-noon") {
    p.description = "One camera on the ground, one sun 30 deg from the zenith: a 2D sky table";
    p.altitude_m = Range{0.0, 0.0};
    p.sun_zenith_deg = {30.0, 30.0};
    p.camera_leaves_atmosphere = false;
    p.scattering_size_mu = 256;
    p.scattering_size_nu = 64;
    p.transmittance_size_mu = 256;
    p.transmittance_size_r = 64;
  } else if (name == "no-mie") {
    p.description = "The full domain, Rayleigh scattering only (Mie still dims the light)";
    p.mie = false;
  } else if (name == "transmittance-only") {
    p.description = "Only the transmittance table (sunlight, fog-free attenuation)";
    p.scattering = false;
  } else {
    std::string names;
    for (const auto& n : builtin_profile_names()) names += (names.empty() ? "" : ", ") + n;
    throw ProfileError("unknown profile \"" + std::string(name) + "\"; built-in profiles: " + names +
                       " (or a profile JSON file, docs/profiles.md)");
  }
  return p;
}

SceneProfile parse_profile_json(std::string_view json_text, std::string_view source) {
  // nlohmann's parser ends the document at a NUL byte and ignores what follows.
  if (const std::string nul = atmosphere::nul_byte_message(json_text, source); !nul.empty()) throw ProfileError(nul);
  ordered_json j;
  try {
    j = ordered_json::parse(json_text);
  } catch (const std::exception& e) {
    fail(source, std::string("not valid JSON: ") + e.what());
  }
  if (!j.is_object()) fail(source, "expected a JSON object (docs/profiles.md)");
  SceneProfile p;
  p.name = "custom";
  static const char* known[] = {"name", "description", "altitude_m", "sun_zenith_deg", "components",
                                "tables", "precision", "camera_leaves_atmosphere", "sizes"};
  for (const auto& [key, value] : j.items()) {
    bool ok = false;
    for (const char* k : known) ok = ok || key == k;
    if (!ok)
      fail(source, "unknown field \"" + key +
                       "\"; expected name, description, altitude_m, sun_zenith_deg, components, "
                       "tables, precision, camera_leaves_atmosphere, sizes");
  }
  auto string_field = [&](const char* key, std::string& out) {
    if (!j.contains(key)) return;
    if (!j[key].is_string()) fail(source, std::string(key) + ": " + j[key].dump() + "; expected a string");
    out = j[key].get<std::string>();
  };
  string_field("name", p.name);
  string_field("description", p.description);
  if (j.contains("altitude_m")) p.altitude_m = parse_range(j["altitude_m"], source, "altitude_m");
  if (j.contains("sun_zenith_deg")) p.sun_zenith_deg = parse_range(j["sun_zenith_deg"], source, "sun_zenith_deg");
  auto name_set = [&](const char* key, const char* a, const char* b, bool& has_a, bool& has_b) {
    if (!j.contains(key)) return;
    const auto& v = j[key];
    if (!v.is_array())
      fail(source, std::string(key) + ": " + v.dump() + "; expected a list of \"" + a + "\", \"" + b + "\"");
    has_a = has_b = false;
    for (const auto& e : v) {
      if (e == a) has_a = true;
      else if (e == b) has_b = true;
      else fail(source, std::string(key) + ": " + e.dump() + "; expected \"" + a + "\" or \"" + b + "\"");
    }
  };
  name_set("components", "rayleigh", "mie", p.rayleigh, p.mie);
  name_set("tables", "transmittance", "scattering", p.transmittance, p.scattering);
  if (j.contains("precision")) {
    const auto& v = j["precision"];
    if (v == "float") p.scattering_precision = Precision::float32;
    else if (v == "half") p.scattering_precision = Precision::float16;
    else fail(source, "precision: " + v.dump() + "; expected \"float\" or \"half\" (half: scattering only)");
  }
  if (j.contains("camera_leaves_atmosphere")) {
    if (!j["camera_leaves_atmosphere"].is_boolean())
      fail(source, "camera_leaves_atmosphere: " + j["camera_leaves_atmosphere"].dump() + "; expected true or false");
    p.camera_leaves_atmosphere = j["camera_leaves_atmosphere"].get<bool>();
  }
  if (j.contains("sizes")) {
    const auto& s = j["sizes"];
    if (!s.is_object()) fail(source, "sizes: expected an object (docs/profiles.md)");
    for (const auto& [key, value] : s.items()) {
      const SizeField* f = nullptr;
      for (const auto& k : kSizes) f = key == k.key ? &k : f;
      if (!f)
        fail(source, "sizes." + key + ": unknown; expected transmittance_mu, transmittance_r, "
                     "scattering_r, scattering_mu, scattering_mu_s, scattering_nu");
      if (!value.is_number_integer() || value.get<long long>() < 1 || value.get<long long>() > 4096)
        fail(source, "sizes." + key + ": " + value.dump() + "; expected an integer in [1, 4096]");
      p.*(f->member) = value.get<int>();
    }
  }
  return p;
}

std::string profile_to_json(const SceneProfile& p) {
  ordered_json j;
  j["name"] = p.name;
  if (!p.description.empty()) j["description"] = p.description;
  if (p.altitude_m) j["altitude_m"] = range_json(*p.altitude_m);
  j["sun_zenith_deg"] = range_json(p.sun_zenith_deg);
  j["components"] = ordered_json::array();
  if (p.rayleigh) j["components"].push_back("rayleigh");
  if (p.mie) j["components"].push_back("mie");
  j["tables"] = ordered_json::array();
  if (p.transmittance) j["tables"].push_back("transmittance");
  if (p.scattering) j["tables"].push_back("scattering");
  j["precision"] = to_string(p.scattering_precision);
  j["camera_leaves_atmosphere"] = p.camera_leaves_atmosphere;
  ordered_json sizes = ordered_json::object();
  for (const auto& f : kSizes)
    if (p.*(f.member) != 0) sizes[f.key] = p.*(f.member);
  if (!sizes.empty()) j["sizes"] = sizes;
  return j.dump();
}

SceneProfile load_profile(const std::string& name_or_path) {
  for (const auto& n : builtin_profile_names())
    if (n == name_or_path) return builtin_profile(n);
  std::error_code ec;
  if (!std::filesystem::exists(name_or_path, ec))
    builtin_profile(name_or_path);  // throws: names the built-ins and the file option
  std::string text;
  try {
    text = atmosphere::read_text_file(name_or_path, "profile file");  // regular file, size cap, no NUL
  } catch (const atmosphere::TextFileError& e) {
    throw ProfileError(e.what());
  }
  return parse_profile_json(text, name_or_path);
}

void validate_profile(const SceneProfile& p, const atmosphere::Atmosphere& atmosphere) {
  const std::string source = "profile \"" + p.name + "\"";
  const double H = atmosphere.thickness_m(), R = atmosphere.bottom_radius_m;
  const Range h = p.altitudes(atmosphere);
  if (!(h.min <= h.max))
    fail(source, "altitude_m " + range_text(h) + ": empty range (min > max)");
  if (h.min < 0.0 || h.max > H)
    fail(source, "altitude_m " + range_text(h) + ": outside the atmosphere [0, " + number(H) +
                     "] m (bottom radius " + number(R) + " m, top radius " + number(atmosphere.top_radius_m) + " m)");
  const Range& s = p.sun_zenith_deg;
  if (!(s.min <= s.max)) fail(source, "sun_zenith_deg " + range_text(s) + ": empty range (min > max)");
  if (s.min < 0.0 || s.max > 180.0) fail(source, "sun_zenith_deg " + range_text(s) + ": outside [0, 180] deg");
  if (!p.transmittance && !p.scattering) fail(source, "tables: empty; expected transmittance, scattering or both");
  if (p.scattering && !p.rayleigh && !p.mie)
    fail(source, "components: empty; expected rayleigh, mie or both (or tables without scattering)");
  if (p.camera_leaves_atmosphere && h.max < H)
    fail(source, "camera_leaves_atmosphere: true, but altitude_m " + range_text(h) +
                     " stops below the top of the atmosphere (" + number(H) + " m)");
  // Twilight: a camera whose sun is below its horizon sees light only from the shadow's exit
  // on, which the sampler looks up at the exit's altitude (anywhere up to the top) and its sun
  // zenith (on the exit's horizon, down to the top's). Suns below the lowest camera's horizon
  // therefore need the whole altitude axis and a sun range reaching the top's horizon.
  const double lowest_horizon = horizon_zenith_deg(R, h.min), top_horizon = horizon_zenith_deg(R, H);
  if (p.scattering && s.max > lowest_horizon && (h.min > 0.0 || h.max < H || s.max < top_horizon || s.min > 90.0))
    fail(source, "sun_zenith_deg " + range_text(s) + " with altitude_m " + range_text(h) +
                     ": suns below the horizon of the lowest camera (zenith > " + number(lowest_horizon) +
                     " deg) need lookups at the shadow's exit, at any altitude up to the top and sun "
                     "zeniths from 90 to " + number(top_horizon) + " deg; lower sun_zenith_deg to " +
                     number(lowest_horizon) + " or use altitude_m [0, " + number(H) +
                     "] with a sun range containing [90, " + number(top_horizon) + "]");
  auto fixed_size = [&](bool fixed, int size, const char* key, const char* axis) {
    if (fixed && size > 1)
      fail(source, std::string("sizes.") + key + ": " + std::to_string(size) + "; a fixed " + axis +
                       " has one texel (1)");
    if (!fixed && size == 1)
      fail(source, std::string("sizes.") + key + ": 1; a " + axis +
                       " range needs >= 2 texels (or make it one value)");
  };
  fixed_size(h.fixed(), p.scattering_size_r, "scattering_r", "altitude");
  fixed_size(s.fixed(), p.scattering_size_mu_s, "scattering_mu_s", "sun zenith");
}

}  // namespace skylut::scene_profiles
