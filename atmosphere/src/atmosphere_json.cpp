// The atmosphere JSON format (docs/atmosphere_format.md): schema checks (fields, types,
// array lengths) into the struct, then validate_atmosphere() for the numeric ranges;
// canonical serialisation; file loading.
#include <cerrno>
#include <cstdio>
#include <initializer_list>
#include <memory>
#include <string>
#include <string_view>
#include <system_error>

#include <nlohmann/json.hpp>

#include "json_document.hpp"
#include "messages.hpp"
#include "skylut/atmosphere/atmosphere.hpp"
#include "skylut/atmosphere/text_file.hpp"

namespace skylut::atmosphere {
namespace {

using nlohmann::json;
using detail::index_path;
using detail::join_path;

using Fields = std::initializer_list<std::string_view>;

std::string type_name(const json& value) {
  switch (value.type()) {
    case json::value_t::null: return "null";
    case json::value_t::boolean: return "a boolean";
    case json::value_t::string: return "a string";
    case json::value_t::array: return "an array";
    case json::value_t::object: return "an object";
    case json::value_t::number_integer:
    case json::value_t::number_unsigned:
    case json::value_t::number_float: return "a number";
    default: return "a binary value";
  }
}

// The offending value as JSON text, shortened so a big object cannot flood the message.
std::string show(const json& value) {
  std::string text = value.dump();
  constexpr std::size_t max_length = 60;
  if (text.size() > max_length) text = text.substr(0, max_length) + "...";
  return text;
}

std::string list_fields(Fields fields) {
  std::string text;
  for (std::string_view f : fields) text += (text.empty() ? "" : ", ") + std::string(f);
  return text;
}

// Reads one document; every message starts with the source and names the JSON path.
class Reader {
 public:
  explicit Reader(std::string_view source) : source_(source) {}

  [[noreturn]] void fail(const std::string& message) const {
    throw AtmosphereError(std::string(source_) + ": " + message);
  }

  [[noreturn]] void wrong_type(const std::string& path, const json& value,
                               std::string_view expected) const {
    fail(path + " = " + show(value) + " has the wrong type (" + type_name(value) +
         "); expected " + std::string(expected));
  }

  // Typos must not pass silently: every key must be one of `allowed`.
  void only_fields(const json& object, const std::string& path, Fields allowed,
                   std::string_view why = {}) const {
    for (const auto& item : object.items()) {
      bool known = false;
      for (std::string_view f : allowed) known = known || item.key() == f;
      if (!known) {
        fail(join_path(path, item.key()) + " is not a known field" + std::string(why) +
             "; allowed fields " + (path.empty() ? "at the top level" : "in " + path) + ": " +
             list_fields(allowed));
      }
    }
  }

  const json& object(const json& value, const std::string& path) const {
    if (!value.is_object()) wrong_type(path, value, "an object");
    return value;
  }

  // nullptr when absent.
  static const json* find(const json& object, std::string_view key) {
    const auto it = object.find(key);
    return it == object.end() ? nullptr : &*it;
  }

  const json& require(const json& object, const std::string& path, std::string_view key,
                      std::string_view expected) const {
    if (const json* value = find(object, key)) return *value;
    fail(join_path(path, key) + " is missing; it is required (" + std::string(expected) + ")");
  }

  double number(const json& value, const std::string& path) const {
    // is_number() is false for booleans, so `true` is not taken for 1.
    if (!value.is_number()) wrong_type(path, value, "a number");
    return value.get<double>();
  }

  Rgb rgb(const json& value, const std::string& path) const {
    constexpr std::string_view expected = "an array of 3 numbers (r, g, b)";
    if (!value.is_array()) wrong_type(path, value, expected);
    if (value.size() != 3) {
      fail(path + " = " + show(value) + " has " + std::to_string(value.size()) +
           " elements; expected " + std::string(expected));
    }
    Rgb out{};
    for (std::size_t i = 0; i < 3; ++i) out[i] = number(value[i], index_path(path, i));
    return out;
  }

  std::string string(const json& value, const std::string& path) const {
    if (!value.is_string()) wrong_type(path, value, "a string");
    const auto& text = value.get_ref<const std::string&>();
    if (text.size() > kMaxTextFieldBytes)  // copied into every table header and the manifest
      fail(path + " is " + std::to_string(text.size()) + " bytes long; allowed: at most " +
           std::to_string(kMaxTextFieldBytes));
    return text;
  }

  // `allow_tent`: only an absorbing layer may have the tent profile (the scattering paths
  // evaluate exponential and constant densities only).
  DensityProfile density(const json& value, const std::string& path, bool allow_tent = false) const {
    object(value, path);
    const std::string type_path = join_path(path, "type");
    // A tent where only the absorbing layer may have one: say so before its fields are refused.
    if (const json* t = find(value, "type"); !allow_tent && t && t->is_string() && *t == "tent")
      fail(type_path + " = \"tent\" is not allowed here; allowed: \"exponential\", \"constant\" "
           "(a tent profile is allowed in absorption.density only)");
    if (allow_tent) {
      only_fields(value, path, {"type", "scale_height_m", "center_altitude_m", "half_width_m"});
    } else {
      only_fields(value, path, {"type", "scale_height_m"});
    }
    const std::string types = allow_tent ? "\"exponential\", \"constant\" or \"tent\""
                                         : "\"exponential\" or \"constant\"";
    const std::string type = string(require(value, path, "type", types), type_path);
    DensityProfile out;
    if (type == "exponential") {
      out.type = DensityType::exponential;
      if (allow_tent) only_fields(value, path, {"type", "scale_height_m"}, " for density type \"exponential\"");
      const std::string h_path = join_path(path, "scale_height_m");
      out.scale_height_m =
          number(require(value, path, "scale_height_m", "a number > 0, metres"), h_path);
    } else if (type == "constant") {
      out.type = DensityType::constant;
      only_fields(value, path, {"type"}, " for density type \"constant\"");
    } else if (type == "tent" && allow_tent) {
      out.type = DensityType::tent;
      only_fields(value, path, {"type", "center_altitude_m", "half_width_m"},
                  " for density type \"tent\"");
      out.center_altitude_m = number(
          require(value, path, "center_altitude_m", "a number, metres above the ground"),
          join_path(path, "center_altitude_m"));
      out.half_width_m = number(require(value, path, "half_width_m", "a number > 0, metres"),
                                join_path(path, "half_width_m"));
    } else if (type == "tent") {
      fail(type_path + " = \"tent\" is not allowed here; allowed: \"exponential\", \"constant\" "
           "(a tent profile is allowed in absorption.density only)");
    } else {
      fail(type_path + " = " + show(value["type"]) + " is not a known density type; allowed: " +
           (allow_tent ? "\"exponential\", \"constant\", \"tent\"" : "\"exponential\", \"constant\""));
    }
    return out;
  }

  AbsorptionComponent absorption(const json& value, const std::string& path) const {
    object(value, path);
    only_fields(value, path, {"extinction_per_m", "density"});
    AbsorptionComponent out;
    out.present = true;
    out.extinction_per_m = rgb(require(value, path, "extinction_per_m", "3 numbers >= 0, per metre"),
                               join_path(path, "extinction_per_m"));
    out.density = density(require(value, path, "density", "an object"), join_path(path, "density"),
                          true);
    return out;
  }

  MiePhase phase(const json& value, const std::string& path) const {
    object(value, path);
    only_fields(value, path, {"type", "g"});
    MiePhase out;
    if (const json* type = find(value, "type")) {
      const std::string name = string(*type, join_path(path, "type"));
      if (name == "cornette-shanks") {
        out.type = PhaseType::cornette_shanks;
      } else if (name == "henyey-greenstein") {
        out.type = PhaseType::henyey_greenstein;
      } else {
        fail(join_path(path, "type") + " = " + show(*type) +
             " is not a known phase function; allowed: \"cornette-shanks\", "
             "\"henyey-greenstein\"");
      }
    }
    out.g = number(require(value, path, "g", "a number, -1 < g < 1"), join_path(path, "g"));
    return out;
  }

  // `phase_out` is non-null for Mie, whose phase function is configurable; Rayleigh's is fixed.
  ScatteringComponent component(const json& value, const std::string& path,
                                MiePhase* phase_out) const {
    object(value, path);
    if (phase_out) {
      only_fields(value, path, {"scattering_per_m", "extinction_per_m", "density", "phase"});
    } else {
      only_fields(value, path, {"scattering_per_m", "extinction_per_m", "density"});
    }
    ScatteringComponent out;
    out.present = true;
    const std::string s_path = join_path(path, "scattering_per_m");
    out.scattering_per_m =
        rgb(require(value, path, "scattering_per_m", "3 numbers >= 0, per metre"), s_path);
    const json* extinction = find(value, "extinction_per_m");
    // No extinction given: no absorption.
    out.extinction_per_m = extinction ? rgb(*extinction, join_path(path, "extinction_per_m"))
                                      : out.scattering_per_m;
    out.density = density(require(value, path, "density", "an object"), join_path(path, "density"));
    if (phase_out) {
      *phase_out = phase(require(value, path, "phase", "an object"), join_path(path, "phase"));
    }
    return out;
  }

  Atmosphere atmosphere(const json& document) const {
    if (!document.is_object()) {
      fail("the document = " + show(document) + " has the wrong type (" + type_name(document) +
           "); expected an object");
    }
    only_fields(document, "", {"name", "description", "bottom_radius_m", "top_radius_m",
                               "solar_irradiance", "rayleigh", "mie", "absorption",
                               "ground_albedo"});
    Atmosphere out;
    if (const json* v = find(document, "name")) out.name = string(*v, "name");
    if (const json* v = find(document, "description")) out.description = string(*v, "description");
    out.bottom_radius_m = number(
        require(document, "", "bottom_radius_m", "a number > 0, metres"), "bottom_radius_m");
    out.top_radius_m = number(
        require(document, "", "top_radius_m", "a number > bottom_radius_m, metres"),
        "top_radius_m");
    if (const json* v = find(document, "solar_irradiance")) {
      out.solar_irradiance = rgb(*v, "solar_irradiance");
    }
    if (const json* v = find(document, "rayleigh")) out.rayleigh = component(*v, "rayleigh", nullptr);
    if (const json* v = find(document, "mie")) out.mie = component(*v, "mie", &out.mie_phase);
    if (const json* v = find(document, "absorption")) out.absorption = absorption(*v, "absorption");
    if (const json* v = find(document, "ground_albedo")) out.ground_albedo = rgb(*v, "ground_albedo");
    return out;
  }

 private:
  std::string_view source_;
};

// Insertion-ordered so the canonical text lists fields in the documented order.
using ordered = nlohmann::ordered_json;

ordered density_json(const DensityProfile& d) {
  ordered out;
  if (d.type == DensityType::constant) {
    out["type"] = "constant";
  } else if (d.type == DensityType::tent) {
    out["type"] = "tent";
    out["center_altitude_m"] = d.center_altitude_m;
    out["half_width_m"] = d.half_width_m;
  } else {
    out["type"] = "exponential";
    out["scale_height_m"] = d.scale_height_m;
  }
  return out;
}

ordered component_json(const ScatteringComponent& c) {
  ordered out;
  out["scattering_per_m"] = c.scattering_per_m;
  out["extinction_per_m"] = c.extinction_per_m;
  out["density"] = density_json(c.density);
  return out;
}

}  // namespace

Atmosphere parse_atmosphere_json(std::string_view json_text, std::string_view source) {
  const json document = detail::parse_json_document(json_text, source);
  Atmosphere atmosphere = Reader(source).atmosphere(document);
  validate_atmosphere(atmosphere, source);
  return atmosphere;
}

std::string atmosphere_to_json(const Atmosphere& a) {
  validate_atmosphere(a, a.name.empty() ? "atmosphere" : "atmosphere '" + a.name + "'");
  ordered out;
  if (!a.name.empty()) out["name"] = a.name;
  if (!a.description.empty()) out["description"] = a.description;
  // Doubles are written in nlohmann's shortest round-trip form, so parsing gives back the
  // identical bits (5.802e-6 -> "5.802e-06").
  out["bottom_radius_m"] = a.bottom_radius_m;
  out["top_radius_m"] = a.top_radius_m;
  out["solar_irradiance"] = a.solar_irradiance;
  if (a.rayleigh.present) out["rayleigh"] = component_json(a.rayleigh);
  if (a.mie.present) {
    ordered mie = component_json(a.mie);
    mie["phase"]["type"] =
        a.mie_phase.type == PhaseType::henyey_greenstein ? "henyey-greenstein" : "cornette-shanks";
    mie["phase"]["g"] = a.mie_phase.g;
    out["mie"] = std::move(mie);
  }
  if (a.absorption.present) {
    ordered absorption;
    absorption["extinction_per_m"] = a.absorption.extinction_per_m;
    absorption["density"] = density_json(a.absorption.density);
    out["absorption"] = std::move(absorption);
  }
  // A black ground (the default) is left out, so files written before the field existed keep
  // their canonical text byte for byte.
  if (a.ground_albedo != Rgb{0, 0, 0}) out["ground_albedo"] = a.ground_albedo;
  try {
    return out.dump(2) + "\n";
  } catch (const nlohmann::json::exception& e) {  // a name or description that is not UTF-8
    throw AtmosphereError("atmosphere_to_json: " + std::string(e.what()));
  }
}

Atmosphere load_atmosphere_file(const std::filesystem::path& path) {
  std::string text;
  try {
    text = read_text_file(path, "atmosphere file");  // regular file, size cap, no NUL
  } catch (const TextFileError& e) {
    throw AtmosphereError(e.what());
  }
  return parse_atmosphere_json(text, path.string());
}

}  // namespace skylut::atmosphere
