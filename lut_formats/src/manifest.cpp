// The manifest of a baked directory, DIR/skylut.json (docs/lut_format.md "Manifest").
#include <cerrno>
#include <climits>
#include <initializer_list>
#include <memory>
#include <set>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "lut_internal.hpp"
#include "skylut/lut_formats/atomic_file.hpp"
#include "skylut/atmosphere/text_file.hpp"

namespace skylut::lut_formats {
namespace {

namespace fs = std::filesystem;
using detail::fail;
using detail::quote;
using Json = nlohmann::ordered_json;

// The manifest's key of an entry: its file name without ".exr".
std::string entry_key(const ManifestEntry& e) {
  for (const auto& f : detail::table_file_names())
    if (e.file == f.file) return f.key;
  return to_string(e.kind);
}

// A parser callback that refuses a key given twice in one object, as atmosphere files do:
// nlohmann would keep the last value silently. "FILE: tables.scattering.bytes appears twice".
Json::parser_callback_t reject_duplicate_keys(const fs::path& file) {
  struct Frame {
    bool object;
    std::string path, key;
    std::set<std::string> keys;
  };
  auto frames = std::make_shared<std::vector<Frame>>();
  return [frames, file](int, Json::parse_event_t event, Json& parsed) {
    auto child_path = [&]() {
      if (frames->empty()) return std::string();
      const Frame& f = frames->back();
      if (!f.object) return f.path + "[]";
      return f.path.empty() ? f.key : f.path + "." + f.key;
    };
    switch (event) {
      case Json::parse_event_t::object_start:
      case Json::parse_event_t::array_start:
        frames->push_back(Frame{event == Json::parse_event_t::object_start, child_path(), {}, {}});
        break;
      case Json::parse_event_t::object_end:
      case Json::parse_event_t::array_end:
        if (!frames->empty()) frames->pop_back();
        break;
      case Json::parse_event_t::key: {
        Frame& f = frames->back();
        f.key = parsed.get<std::string>();
        if (!f.keys.insert(f.key).second)
          fail(file, child_path() + " appears twice; each field may appear only once");
        break;
      }
      case Json::parse_event_t::value: break;
    }
    return true;
  };
}

// Typos and stray fields must not pass silently: every key of `object` must be in `allowed`.
void only_fields(const Json& object, const std::string& path, std::initializer_list<const char*> allowed,
                 const std::string& where) {
  for (auto it = object.begin(); it != object.end(); ++it) {
    bool known = false;
    std::string list;
    for (const char* a : allowed) {
      known = known || it.key() == a;
      list += (list.empty() ? "" : ", ") + std::string(a);
    }
    if (!known)
      fail(where, (path.empty() ? it.key() : path + "." + it.key()) + ": not a known field; allowed " +
                      (path.empty() ? "at the top level" : "in " + path) + ": " + list +
                      " (docs/lut_format.md)");
  }
}

Json entry_to_json(const ManifestEntry& e) {
  const TableMetadata& m = e.meta;
  Json sizes = Json::object();
  sizes["r"] = m.size_r;
  sizes["mu"] = m.size_mu;
  if (e.kind == TableKind::scattering) {
    sizes["mu_s"] = m.size_mu_s;
    sizes["nu"] = m.size_nu;
  }
  Json j = Json::object();
  j["file"] = e.file;
  j["width"] = m.width();
  j["height"] = m.height();
  j["sizes"] = sizes;
  if (e.kind == TableKind::scattering) {
    j["mu_s_min"] = m.mu_s_min;
    j["domain"] = Json{{"altitude_m", Json::array({m.altitude_min_m, m.altitude_top_m()})},
                       {"sun_zenith_deg", Json::array({m.sun_zenith_min_deg, m.sun_zenith_max_deg})}};
    j["components"] = m.components();
    if (m.multiple) j["multiple_scattering"] = m.multiple_scattering;
  }
  j["precision"] = to_string(m.precision);
  j["bytes"] = e.bytes;
  j["sha256"] = e.sha256;
  j["content_hash"] = m.content_hash;
  return j;
}

Json verified_error_json(const VerifiedError& e) {
  Json j = Json::object();
  j["count"] = e.count;
  j["median"] = e.median;
  j["p99"] = e.p99;
  j["max"] = e.max;
  return j;
}

Json verification_to_json(const Verification& v) {
  Json j = Json::object();
  j["samples"] = v.samples;
  j["seed"] = v.seed;
  j["twilight_samples"] = v.twilight_samples;
  j["reference_tolerance"] = v.reference_tolerance;
  if (v.transmittance) j["transmittance"] = verified_error_json(*v.transmittance);
  if (v.radiance) j["radiance"] = verified_error_json(*v.radiance);
  if (v.radiance_sun_up) j["radiance_sun_up"] = verified_error_json(*v.radiance_sun_up);
  j["worst"] = Json{{"quantity", v.worst_quantity},
                    {"error", v.worst_error},
                    {"altitude_m", v.worst_altitude_m},
                    {"view_zenith_deg", v.worst_view_zenith_deg},
                    {"sun_zenith_deg", v.worst_sun_zenith_deg},
                    {"azimuth_deg", v.worst_azimuth_deg}};
  return j;
}

std::string manifest_text(const Manifest& m, const std::string& where) {
  Json atmosphere;
  try {
    atmosphere = Json::parse(m.atmosphere_json);
  } catch (const Json::exception& e) {
    fail(where, std::string("atmosphere: not valid JSON (") + e.what() +
                    "); expected an atmosphere JSON");
  }
  Json tables = Json::object();
  for (const ManifestEntry& e : m.tables) tables[entry_key(e)] = entry_to_json(e);
  Json j = Json::object();
  j["skylut_manifest_version"] = m.manifest_version;
  j["generator_version"] = m.generator_version;
  j["atmosphere"] = atmosphere;
  j["tables"] = tables;
  if (!m.profile_json.empty()) {
    try {
      j["profile"] = Json::parse(m.profile_json);
    } catch (const Json::exception& e) {
      fail(where, std::string("profile: not valid JSON (") + e.what() + ")");
    }
  }
  j["quadrature"] = Json{{"rule", m.quadrature},
                         {"transmittance_samples", m.transmittance_samples},
                         {"scattering_samples", m.scattering_samples}};
  if (!m.warnings.empty()) j["warnings"] = m.warnings;  // absent: the bake did not warn
  if (!m.params.empty()) {
    Json params = Json::object();
    for (const ParamsMember& p : m.params)
      params[p.name] = p.values.size() == 1 ? Json(p.values[0]) : Json(p.values);
    j["params"] = params;
    j["params_std140_base64"] = m.params_std140_base64;
  }
  if (m.verification) j["verification"] = verification_to_json(*m.verification);
  return j.dump(2) + "\n";
}

// Typed field access with JSON-path messages ("tables.scattering.sizes.mu: missing; ...").
class Fields {
 public:
  Fields(const Json& object, std::string path, const std::string& where)
      : object_(object), path_(std::move(path)), where_(where) {}

  const Json& get(const char* key, const char* expected) const {
    const auto it = object_.find(key);
    if (it == object_.end()) fail(where_, name(key) + ": missing; expected " + expected);
    return *it;
  }
  Fields object(const char* key) const {
    const Json& v = get(key, "an object");
    if (!v.is_object()) wrong(key, v, "an object");
    return Fields(v, name(key), where_);
  }
  std::string string(const char* key) const {
    const Json& v = get(key, "a string");
    if (!v.is_string()) wrong(key, v, "a string");
    return v.get<std::string>();
  }
  int integer(const char* key, long long min = INT_MIN) const {
    const Json& v = get(key, "an integer");
    if (!v.is_number_integer()) wrong(key, v, "an integer");
    const std::string expected = min == INT_MIN ? "an int" : "an int >= " + std::to_string(min);
    long long value = 0;
    if (v.is_number_unsigned()) {
      const auto u = v.get<unsigned long long>();
      if (u > static_cast<unsigned long long>(INT_MAX)) wrong(key, v, expected);
      value = static_cast<long long>(u);
    } else {
      value = v.get<long long>();
    }
    if (value > INT_MAX || value < min) wrong(key, v, expected);
    return static_cast<int>(value);
  }
  std::uintmax_t unsigned_integer(const char* key) const {
    const Json& v = get(key, "a non-negative integer");
    if (!v.is_number_unsigned()) wrong(key, v, "a non-negative integer");
    return static_cast<std::uintmax_t>(v.get<unsigned long long>());
  }
  double number(const char* key) const {
    const Json& v = get(key, "a number");
    if (!v.is_number()) wrong(key, v, "a number");
    return v.get<double>();
  }
  const Json& json() const { return object_; }
  const std::string& path() const { return path_; }
  std::string name(const std::string& key) const {
    return path_.empty() ? key : path_ + "." + key;
  }
  [[noreturn]] void wrong(const std::string& key, const Json& v,
                          const std::string& expected) const {
    std::string text = v.dump();
    if (text.size() > 60) text = text.substr(0, 57) + "...";
    fail(where_, name(key) + ": " + text + "; expected " + expected);
  }

 private:
  const Json& object_;
  std::string path_;
  const std::string& where_;
};

bool plain_file_name(const std::string& name) {
  return !name.empty() && name != "." && name != ".." && name.find('/') == std::string::npos &&
         name.find('\0') == std::string::npos;
}

VerifiedError verified_error_from_json(const Fields& f, const std::string& where) {
  only_fields(f.json(), f.path(), {"count", "median", "p99", "max"}, where);
  VerifiedError e;
  e.count = f.unsigned_integer("count");
  e.median = f.number("median");
  e.p99 = f.number("p99");
  e.max = f.number("max");
  if (!(e.median >= 0.0 && e.median <= e.p99 && e.p99 <= e.max))
    f.wrong("p99", f.json().at("p99"), "0 <= median <= p99 <= max");
  return e;
}

Verification verification_from_json(const Fields& f, const std::string& where) {
  only_fields(f.json(), f.path(), {"samples", "seed", "twilight_samples", "reference_tolerance",
                                   "transmittance", "radiance", "radiance_sun_up", "worst"}, where);
  Verification v;
  v.samples = f.unsigned_integer("samples");
  v.seed = f.unsigned_integer("seed");
  v.twilight_samples = f.unsigned_integer("twilight_samples");
  if (v.twilight_samples > v.samples)
    f.wrong("twilight_samples", f.json().at("twilight_samples"), "at most samples");
  v.reference_tolerance = f.number("reference_tolerance");
  if (f.json().contains("transmittance")) v.transmittance = verified_error_from_json(f.object("transmittance"), where);
  if (f.json().contains("radiance")) v.radiance = verified_error_from_json(f.object("radiance"), where);
  if (f.json().contains("radiance_sun_up"))
    v.radiance_sun_up = verified_error_from_json(f.object("radiance_sun_up"), where);
  const Fields worst = f.object("worst");
  only_fields(worst.json(), worst.path(),
              {"quantity", "error", "altitude_m", "view_zenith_deg", "sun_zenith_deg", "azimuth_deg"}, where);
  v.worst_quantity = worst.string("quantity");
  if (v.worst_quantity != "radiance" && v.worst_quantity != "transmittance")
    worst.wrong("quantity", worst.json().at("quantity"), "\"radiance\" or \"transmittance\"");
  v.worst_error = worst.number("error");
  v.worst_altitude_m = worst.number("altitude_m");
  v.worst_view_zenith_deg = worst.number("view_zenith_deg");
  v.worst_sun_zenith_deg = worst.number("sun_zenith_deg");
  v.worst_azimuth_deg = worst.number("azimuth_deg");
  return v;
}

ManifestEntry entry_from_json(TableKind kind, const Fields& f, const Manifest& m,
                              const std::string& where) {
  ManifestEntry e;
  e.kind = kind;
  e.file = f.string("file");
  if (!plain_file_name(e.file))
    f.wrong("file", Json(e.file), "a file name inside the directory");
  TableMetadata& meta = e.meta;
  meta.kind = kind;
  const bool scattering = kind == TableKind::scattering;
  const std::string table_path = f.name("");
  const std::string entry_path = table_path.substr(0, table_path.size() - 1);  // "tables.KIND"
  if (scattering)
    only_fields(f.json(), entry_path, {"file", "width", "height", "sizes", "mu_s_min", "domain", "components",
                                       "multiple_scattering", "precision", "bytes", "sha256", "content_hash"},
                where);
  else
    only_fields(f.json(), entry_path, {"file", "width", "height", "sizes", "precision", "bytes", "sha256",
                                       "content_hash"}, where);
  const Fields sizes = f.object("sizes");
  if (scattering)
    only_fields(sizes.json(), entry_path + ".sizes", {"r", "mu", "mu_s", "nu"}, where);
  else
    only_fields(sizes.json(), entry_path + ".sizes", {"r", "mu"}, where);
  meta.size_r = sizes.integer("r", 1);
  meta.size_mu = sizes.integer("mu", 4);
  if (meta.size_mu % 2 != 0)  // both tables split the view axis at the horizon
    sizes.wrong("mu", Json(meta.size_mu), "an even number >= 4 (sky and ground halves)");
  if (kind == TableKind::scattering) {
    meta.size_mu_s = sizes.integer("mu_s", 1);
    meta.size_nu = sizes.integer("nu", 2);
    meta.mu_s_min = f.number("mu_s_min");
    if (!(meta.mu_s_min >= -1.0 && meta.mu_s_min <= 1.0))
      f.wrong("mu_s_min", Json(meta.mu_s_min), "a value in [-1, 1]");
    const Fields domain = f.object("domain");
    only_fields(domain.json(), entry_path + ".domain", {"altitude_m", "sun_zenith_deg"}, where);
    auto range = [&](const char* key, double& lo, double& hi) {
      const Json& v = domain.get(key, "[min, max]");
      if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number() ||
          !(v[0].get<double>() <= v[1].get<double>()))
        domain.wrong(key, v, "[min, max] with min <= max");
      lo = v[0].get<double>();
      hi = v[1].get<double>();
    };
    range("altitude_m", meta.altitude_min_m, meta.altitude_max_m);
    range("sun_zenith_deg", meta.sun_zenith_min_deg, meta.sun_zenith_max_deg);
    const std::string components = f.string("components");
    meta.rayleigh = components == "rayleigh";
    meta.mie = components == "mie";
    meta.multiple = components == "multiple";
    if (meta.component_count() == 0)
      f.wrong("components", Json(components), "\"rayleigh\", \"mie\" or \"multiple\" (one component per file)");
    // The method of the multiple component, given exactly with it.
    if (meta.multiple) {
      meta.multiple_scattering = f.string("multiple_scattering");
      if (meta.multiple_scattering != "approx" && meta.multiple_scattering != "orders")
        f.wrong("multiple_scattering", Json(meta.multiple_scattering), "\"approx\" or \"orders\"");
    } else if (f.json().contains("multiple_scattering")) {
      f.wrong("multiple_scattering", f.json()["multiple_scattering"],
              "no such field: only the \"multiple\" component has a method");
    }
  }
  (void)detail::pixel_count(meta, where);
  const int width = f.integer("width");
  if (width != meta.width())
    f.wrong("width", Json(width), std::to_string(meta.width()) + " (from sizes)");
  const int height = f.integer("height");
  if (height != meta.height())
    f.wrong("height", Json(height), std::to_string(meta.height()) + " (from sizes)");
  const std::string precision = f.string("precision");
  const auto p = detail::parse_precision(precision);
  if (!p || (kind == TableKind::transmittance && *p == Precision::float16))
    f.wrong("precision", Json(precision),
            kind == TableKind::transmittance ? "\"float\"" : "\"float\" or \"half\"");
  meta.precision = *p;
  e.bytes = f.unsigned_integer("bytes");
  e.sha256 = f.string("sha256");
  if (!detail::is_sha256_hex(e.sha256))
    f.wrong("sha256", Json(e.sha256), "64 lowercase hex digits");
  meta.content_hash = f.string("content_hash");
  if (!detail::is_content_hash(meta.content_hash))
    f.wrong("content_hash", Json(meta.content_hash), "\"sha256:\" + 64 lowercase hex digits");

  // The fields the manifest holds once for all tables.
  meta.atmosphere_json = m.atmosphere_json;
  const atmosphere::Atmosphere atmosphere = atmosphere::parse_atmosphere_json(m.atmosphere_json, where);
  meta.bottom_radius_m = atmosphere.bottom_radius_m;
  meta.top_radius_m = atmosphere.top_radius_m;
  meta.generator_version = m.generator_version;
  meta.quadrature = m.quadrature;
  meta.samples =
      kind == TableKind::transmittance ? m.transmittance_samples : m.scattering_samples;
  return e;
}

}  // namespace

namespace detail {

nlohmann::ordered_json load_manifest_json(const fs::path& dir) {
  std::error_code ec;
  const auto status = fs::status(dir, ec);
  if (!fs::exists(status)) fail(dir, "no such directory; expected a baked directory");
  if (!fs::is_directory(status)) fail(dir, "not a directory; expected a baked directory");
  const fs::path file = dir / kManifestFile;
  if (!fs::exists(file, ec))
    fail(dir, std::string("no ") + kManifestFile + "; is this a baked directory?");
  std::string text;
  try {
    text = atmosphere::read_text_file(file, "manifest");  // regular file, size cap, no NUL
  } catch (const atmosphere::TextFileError& e) {
    throw LutError(std::string(e.what()) + "; expected the manifest (docs/lut_format.md)");
  }
  try {
    return Json::parse(text, reject_duplicate_keys(file));
  } catch (const Json::exception& e) {
    fail(file, std::string("not valid JSON (") + e.what() +
                   "); expected the manifest (docs/lut_format.md)");
  }
}

void check_agrees_with_manifest(const Manifest& manifest, const TableMetadata& meta,
                                const std::string& where) {
  if (meta.generator_version != manifest.generator_version)
    fail(where, "skylut:generator_version: " + quote(meta.generator_version) + "; expected " +
                    quote(manifest.generator_version) + " (the manifest's generator_version)");
  if (!same_atmosphere(meta.atmosphere_json, manifest.atmosphere_json))
    fail(where, "skylut:atmosphere: differs from the manifest's atmosphere; expected the same "
                "atmosphere for every table of the directory");
  if (meta.quadrature != manifest.quadrature)
    fail(where, "skylut:quadrature: " + quote(meta.quadrature) + "; expected " +
                    quote(manifest.quadrature) + " (the manifest's quadrature.rule)");
  if (!compatible_profiles(meta.profile_json, manifest.profile_json))
    fail(where, "skylut:profile: " + quote(meta.profile_json) + "; expected " +
                    quote(manifest.profile_json) + " (the manifest's profile)");
  const bool t = meta.kind == TableKind::transmittance;
  const int samples = t ? manifest.transmittance_samples : manifest.scattering_samples;
  if (meta.samples != samples)
    fail(where, "skylut:samples: " + std::to_string(meta.samples) + "; expected " +
                    std::to_string(samples) + " (the manifest's quadrature." +
                    (t ? "transmittance_samples" : "scattering_samples") + ")");
}

}  // namespace detail

Manifest write_manifest(const fs::path& dir, const Manifest& base,
                        const std::map<std::string, WrittenFile>& written) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) fail(dir, "not a directory; expected a baked directory");
  Manifest m = base;
  m.manifest_version = kManifestVersion;
  m.tables.clear();
  if (fs::exists(dir / kScatteringFile, ec))
    fail(dir / kScatteringFile, "a schema 1 table (Rayleigh and Mie in one file); expected scattering_rayleigh.exr "
                                "and scattering_mie.exr: re-bake the directory with this version's `skylut bake`");
  for (const auto& name : detail::table_file_names()) {
    const TableKind kind = name.kind;
    const fs::path file = dir / name.file;
    if (!fs::exists(file, ec)) continue;
    ManifestEntry e;
    e.kind = kind;
    e.file = name.file;
    e.bytes = fs::file_size(file, ec);
    if (ec) fail(file, "cannot read the file size: " + ec.message());
    // A size that disagrees means the file is not the one written: read and hash what is there.
    const auto known = written.find(e.file);
    const bool as_written = known != written.end() && known->second.bytes == e.bytes;
    e.meta = as_written && known->second.meta ? *known->second.meta : read_table_metadata(file);
    if (e.meta.kind != kind || (kind == TableKind::scattering && e.meta.components() != name.component))
      fail(file, std::string("skylut:table: ") + to_string(e.meta.kind) + ", skylut:components: " +
                     quote(e.meta.kind == TableKind::scattering ? e.meta.components() : "") + "; expected " +
                     to_string(kind) + (*name.component ? std::string(", ") + quote(name.component) : "") +
                     " (from the file name)");
    e.sha256 = as_written ? known->second.sha256 : file_sha256(file);
    m.tables.push_back(std::move(e));
  }
  if (m.tables.empty())
    fail(dir, std::string("no table files; expected ") + kTransmittanceFile + ", " + kScatteringRayleighFile +
                  ", " + kScatteringMieFile + " and/or " + kScatteringMultipleFile);

  // Fields left empty in `base` come from the tables; the rest must agree with them.
  const TableMetadata& first = m.tables.front().meta;
  if (m.generator_version.empty()) m.generator_version = first.generator_version;
  if (m.atmosphere_json.empty()) m.atmosphere_json = first.atmosphere_json;
  if (m.quadrature.empty()) m.quadrature = first.quadrature;
  for (const ManifestEntry& e : m.tables) {
    int& samples = e.kind == TableKind::transmittance ? m.transmittance_samples
                                                      : m.scattering_samples;
    if (samples == 0) samples = e.meta.samples;
  }
  try {
    (void)atmosphere::parse_atmosphere_json(m.atmosphere_json, "manifest atmosphere");
  } catch (const atmosphere::AtmosphereError& e) {
    fail(dir / kManifestFile, std::string("atmosphere: does not parse (") + e.what() +
                                  "); expected an atmosphere JSON");
  }
  for (const ManifestEntry& e : m.tables)
    detail::check_agrees_with_manifest(m, e.meta, (dir / e.file).string());

  const fs::path destination = dir / kManifestFile;
  const std::string text = manifest_text(m, destination.string());
  atomic_write(destination, [&](const fs::path& temporary) {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(std::string("cannot create: ") + std::strerror(errno));
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    out.close();
    if (!out) throw std::runtime_error("write failed");
  });
  return m;
}

Manifest read_manifest(const fs::path& dir) {
  const fs::path file = dir / kManifestFile;
  const std::string where = file.string();
  const Json json = detail::load_manifest_json(dir);
  if (!json.is_object())
    fail(where, "top level: " + std::string(json.type_name()) + "; expected an object");
  const Fields top(json, "", where);
  only_fields(json, "", {"skylut_manifest_version", "generator_version", "atmosphere", "tables", "profile",
                         "quadrature", "warnings", "params", "params_std140_base64", "verification"}, where);
  Manifest m;
  m.manifest_version = top.integer("skylut_manifest_version");
  if (m.manifest_version == 1)
    fail(where, "skylut_manifest_version: 1 (the previous layout: layered channel names, Rayleigh and Mie in one "
                "scattering.exr); expected " + std::to_string(kManifestVersion) +
                " (plain R, G, B files): re-bake the directory with this version's `skylut bake ... --out DIR`");
  if (m.manifest_version < kOldestManifestVersion || m.manifest_version > kManifestVersion)
    fail(where, "skylut_manifest_version: " + std::to_string(m.manifest_version) + "; expected " +
                    std::to_string(kOldestManifestVersion) + " to " + std::to_string(kManifestVersion));
  m.generator_version = top.string("generator_version");
  const Fields atmosphere = top.object("atmosphere");
  try {
    m.atmosphere_json =
        atmosphere::atmosphere_to_json(atmosphere::parse_atmosphere_json(atmosphere.json().dump(), "atmosphere"));
  } catch (const atmosphere::AtmosphereError& e) {
    fail(where, std::string("atmosphere: does not parse (") + e.what() +
                    "); expected an atmosphere (docs/atmosphere_format.md)");
  }
  const Fields quadrature = top.object("quadrature");
  only_fields(quadrature.json(), "quadrature", {"rule", "transmittance_samples", "scattering_samples"}, where);
  m.quadrature = quadrature.string("rule");
  m.transmittance_samples = quadrature.integer("transmittance_samples", 0);
  m.scattering_samples = quadrature.integer("scattering_samples", 0);
  if (const auto it = json.find("profile"); it != json.end()) {
    if (!it->is_object()) top.wrong("profile", *it, "an object (docs/profiles.md)");
    m.profile_json = it->dump();
  }
  // Optional: manifests written before the field existed have no warnings recorded.
  if (const auto it = json.find("warnings"); it != json.end()) {
    if (!it->is_array()) top.wrong("warnings", *it, "an array of strings");
    for (std::size_t i = 0; i < it->size(); ++i) {
      const Json& w = (*it)[i];
      if (!w.is_string())
        top.wrong("warnings[" + std::to_string(i) + "]", w, "a string");
      m.warnings.push_back(w.get<std::string>());
    }
  }

  // Optional (manifests written before the fields existed): the parameter block.
  if (const auto it = json.find("params"); it != json.end()) {
    if (!it->is_object()) top.wrong("params", *it, "an object: each member of SkylutParams by its GLSL name");
    for (auto p = it->begin(); p != it->end(); ++p) {
      ParamsMember member{p.key(), {}};
      const Json& v = p.value();
      if (v.is_number()) member.values.push_back(v.get<double>());
      else if (v.is_array() && v.size() == 3 && v[0].is_number() && v[1].is_number() && v[2].is_number())
        for (const Json& x : v) member.values.push_back(x.get<double>());
      else top.wrong("params." + p.key(), v, "a number (float member) or [x, y, z] (vec3 member)");
      m.params.push_back(std::move(member));
    }
    m.params_std140_base64 = top.string("params_std140_base64");
    const std::string& b = m.params_std140_base64;
    if (b.empty() || b.size() % 4 != 0 ||
        b.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/=") != std::string::npos)
      top.wrong("params_std140_base64", Json(b), "the block's bytes in base64 (RFC 4648)");
  } else if (json.contains("params_std140_base64")) {
    fail(where, "params_std140_base64: present without params; expected both or neither");
  }

  // Optional: absent when the bake skipped it, and in manifests written before the field existed.
  if (json.contains("verification")) m.verification = verification_from_json(top.object("verification"), where);

  const Fields tables = top.object("tables");
  if (tables.json().empty())
    fail(where, "tables: {}; expected at least one of \"transmittance\", \"scattering\"");
  for (auto it = tables.json().begin(); it != tables.json().end(); ++it) {
    const detail::TableFileName* name = nullptr;
    for (const auto& n : detail::table_file_names())
      if (it.key() == n.key) name = &n;
    if (!name)
      fail(where, "tables." + it.key() + ": unknown table; expected \"transmittance\", "
                  "\"scattering_rayleigh\", \"scattering_mie\" or \"scattering_multiple\"");
    ManifestEntry e = entry_from_json(name->kind, tables.object(it.key().c_str()), m, where);
    if (e.file != name->file) tables.object(it.key().c_str()).wrong("file", Json(e.file), quote(name->file));
    if (name->kind == TableKind::scattering && e.meta.components() != name->component)
      tables.object(it.key().c_str()).wrong("components", Json(e.meta.components()), quote(name->component));
    m.tables.push_back(std::move(e));
  }
  return m;
}

bool compatible_profiles(const std::string& a, const std::string& b) {
  if (a == b) return true;
  try {
    Json ja = Json::parse(a), jb = Json::parse(b);
    for (const char* key : {"tables", "sizes"}) {
      ja.erase(key);
      jb.erase(key);
    }
    return ja == jb;
  } catch (const std::exception&) {
    return false;
  }
}

}  // namespace skylut::lut_formats
