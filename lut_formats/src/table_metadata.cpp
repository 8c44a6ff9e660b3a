// TableMetadata helpers and the validation shared by write_table and read_table.
#include <algorithm>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <system_error>

#include <Imath/half.h>

#include "lut_internal.hpp"
#include "skylut/atmosphere/number_text.hpp"

namespace skylut::lut_formats {

const char* to_string(TableKind kind) {
  switch (kind) {
    case TableKind::transmittance: return "transmittance";
    case TableKind::scattering: return "scattering";
  }
  return "?";
}

const char* to_string(Precision p) {
  switch (p) {
    case Precision::float32: return "float";
    case Precision::float16: return "half";
  }
  return "?";
}

int TableMetadata::width() const {
  const long long w = kind == TableKind::transmittance
                          ? static_cast<long long>(size_mu)
                          : static_cast<long long>(size_nu) * size_mu_s;
  return static_cast<int>(w);
}

int TableMetadata::height() const {
  const long long h = kind == TableKind::transmittance
                          ? static_cast<long long>(size_r)
                          : static_cast<long long>(size_r) * size_mu;
  return static_cast<int>(h);
}

std::vector<std::string> TableMetadata::channel_names() const {
  if (kind == TableKind::transmittance || component_count() == 1) return {"R", "G", "B"};
  std::vector<std::string> names;
  for (const auto& [held, name] : {std::pair{rayleigh, "rayleigh"}, {mie, "mie"}, {multiple, "multiple"}})
    if (held)
      for (const char* channel : {".R", ".G", ".B"}) names.push_back(std::string(name) + channel);
  return names;
}

double sun_cosine(double zenith_deg) {
  if (zenith_deg <= 0.0) return 1.0;
  if (zenith_deg >= 180.0) return -1.0;
  if (zenith_deg == 90.0) return 0.0;
  return std::cos(zenith_deg * (3.14159265358979323846 / 180.0));
}

SunCosineRange TableMetadata::multiple_mu_s_range() const {
  const double hi = mu_s_hi();
  return {std::min(sun_cosine(std::min(sun_zenith_max_deg, kMultipleSunZenithMaxDeg)), hi), hi};
}

double TableMetadata::altitude_top_m() const {
  return altitude_max_m < 0.0 ? top_radius_m - bottom_radius_m : altitude_max_m;
}

std::string TableMetadata::components() const {
  std::string out;
  for (const auto& [held, name] : {std::pair{rayleigh, "rayleigh"}, {mie, "mie"}, {multiple, "multiple"}})
    if (held) out += (out.empty() ? "" : ",") + std::string(name);
  return out;
}

namespace detail {

void fail(const std::string& where, const std::string& what) {
  throw LutError(where.empty() ? what : where + ": " + what);
}

std::string format_number(double value) { return atmosphere::number_text(value); }

std::string quote(std::string_view text) {
  std::string out = "\"";
  for (const char ch : text) {
    const auto u = static_cast<unsigned char>(ch);
    if (ch == '"' || ch == '\\') {
      out += '\\';
      out += ch;
    } else if (u < 0x20 || u == 0x7f) {
      static const char* hex = "0123456789abcdef";
      out += "\\x";
      out += hex[u >> 4];
      out += hex[u & 15];
    } else {
      out += ch;
    }
  }
  out += '"';
  return out;
}

std::optional<TableKind> parse_table_kind(std::string_view text) {
  if (text == "transmittance") return TableKind::transmittance;
  if (text == "scattering") return TableKind::scattering;
  return std::nullopt;
}

std::optional<Precision> parse_precision(std::string_view text) {
  if (text == "float") return Precision::float32;
  if (text == "half") return Precision::float16;
  return std::nullopt;
}

namespace {

void check_positive_size(const char* name, int value, const std::string& where) {
  if (value <= 0)
    fail(where, std::string(name) + ": " + std::to_string(value) + "; expected > 0");
}

}  // namespace

atmosphere::Atmosphere validate_metadata(const TableMetadata& meta, const std::string& where) {
  if (meta.schema_version < kOldestSchemaVersion || meta.schema_version > kSchemaVersion)
    fail(where, "skylut:schema_version: " + std::to_string(meta.schema_version) + "; expected " +
                    std::to_string(kOldestSchemaVersion) + " to " + std::to_string(kSchemaVersion) +
                    " (the schemas this reader implements)");
  if (meta.mapping != kMappingId)
    fail(where, "skylut:mapping: " + quote(meta.mapping) + "; expected " + quote(kMappingId));
  if (meta.mapping_version < kOldestMappingVersion || meta.mapping_version > kMappingVersion)
    fail(where, "skylut:mapping_version: " + std::to_string(meta.mapping_version) + "; expected " +
                    std::to_string(kOldestMappingVersion) + " to " + std::to_string(kMappingVersion) +
                    " (the mappings this reader implements)");
  if (meta.multiple && meta.mapping_version < 4)
    fail(where, "skylut:mapping_version: " + std::to_string(meta.mapping_version) +
                    " in a multiple-scattering table; expected 4 (its view axis changed in version 4, and "
                    "this reader does not sample the old one): re-bake the directory with this version's "
                    "`skylut bake ... --multiple-scattering " +
                    (meta.multiple_scattering.empty() ? std::string("orders") : meta.multiple_scattering) +
                    " --out DIR`");
  const bool scattering = meta.kind == TableKind::scattering;
  check_positive_size("skylut:size_r", meta.size_r, where);
  check_positive_size("skylut:size_mu", meta.size_mu, where);
  if (meta.size_mu % 2 != 0 || meta.size_mu < 4)
    fail(where, "skylut:size_mu: " + std::to_string(meta.size_mu) +
                    "; expected an even number >= 4 (sky and ground halves)");
  if (scattering) {
    check_positive_size("skylut:size_mu_s", meta.size_mu_s, where);
    if (meta.size_nu < 2)
      fail(where, "skylut:size_nu: " + std::to_string(meta.size_nu) + "; expected >= 2");
    if (!std::isfinite(meta.mu_s_min) || meta.mu_s_min < -1.0 || meta.mu_s_min > 1.0)
      fail(where, "skylut:mu_s_min: " + format_number(meta.mu_s_min) +
                      "; expected a finite value in [-1, 1]");
    if (meta.component_count() == 0)
      fail(where, "skylut:components: \"\"; expected \"rayleigh,mie\", \"rayleigh\", \"mie\" or \"multiple\"");
    if (meta.multiple_scattering != "none" && meta.multiple_scattering != "approx" &&
        meta.multiple_scattering != "orders")
      fail(where, "skylut:multiple_scattering: " + quote(meta.multiple_scattering) +
                      "; expected \"none\", \"approx\" or \"orders\"");
    if (meta.multiple != (meta.multiple_scattering != "none"))
      fail(where, "skylut:multiple_scattering: " + quote(meta.multiple_scattering) + " with skylut:components " +
                      quote(meta.components()) +
                      "; expected a method (\"approx\" or \"orders\") exactly when the table holds the multiple "
                      "component");
  }
  (void)pixel_count(meta, where);  // width/height/count fit

  if (!std::isfinite(meta.bottom_radius_m) || meta.bottom_radius_m <= 0.0)
    fail(where, "skylut:bottom_radius_m: " + format_number(meta.bottom_radius_m) +
                    "; expected a finite value > 0");
  if (!std::isfinite(meta.top_radius_m) || meta.top_radius_m <= meta.bottom_radius_m)
    fail(where, "skylut:top_radius_m: " + format_number(meta.top_radius_m) +
                    "; expected a finite value > skylut:bottom_radius_m (" +
                    format_number(meta.bottom_radius_m) + ")");
  atmosphere::Atmosphere atmosphere;
  try {
    atmosphere = atmosphere::parse_atmosphere_json(meta.atmosphere_json, "skylut:atmosphere");
  } catch (const atmosphere::AtmosphereError& e) {
    fail(where, std::string("skylut:atmosphere: does not parse (") + e.what() +
                    "); expected an atmosphere JSON (docs/atmosphere_format.md)");
  }
  if (atmosphere.bottom_radius_m != meta.bottom_radius_m)
    fail(where, "skylut:bottom_radius_m: " + format_number(meta.bottom_radius_m) +
                    "; expected " + format_number(atmosphere.bottom_radius_m) +
                    " (bottom_radius_m of skylut:atmosphere)");
  if (atmosphere.top_radius_m != meta.top_radius_m)
    fail(where, "skylut:top_radius_m: " + format_number(meta.top_radius_m) + "; expected " +
                    format_number(atmosphere.top_radius_m) +
                    " (top_radius_m of skylut:atmosphere)");
  if (scattering) {  // the domain (docs/lut_format.md "Domain")
    const double h0 = meta.altitude_min_m, h1 = meta.altitude_top_m(), top = atmosphere.thickness_m();
    if (!std::isfinite(h0) || !std::isfinite(h1) || h0 < 0.0 || h1 < h0 || h1 > top)
      fail(where, "skylut:altitude_min_m, skylut:altitude_max_m: " + format_number(h0) + ", " +
                      format_number(h1) + "; expected 0 <= min <= max <= " + format_number(top) +
                      " (the atmosphere's thickness)");
    const double s0 = meta.sun_zenith_min_deg, s1 = meta.sun_zenith_max_deg;
    if (!std::isfinite(s0) || !std::isfinite(s1) || s0 < 0.0 || s1 < s0 || s1 > 180.0)
      fail(where, "skylut:sun_zenith_min_deg, skylut:sun_zenith_max_deg: " + format_number(s0) +
                      ", " + format_number(s1) + "; expected 0 <= min <= max <= 180");
    if ((meta.size_r == 1) != (h0 == h1))
      fail(where, "skylut:size_r: " + std::to_string(meta.size_r) + " with altitudes [" +
                      format_number(h0) + ", " + format_number(h1) +
                      "]; expected 1 exactly when the altitude is one value");
    if ((meta.size_mu_s == 1) != (s0 == s1))
      fail(where, "skylut:size_mu_s: " + std::to_string(meta.size_mu_s) + " with sun zeniths [" +
                      format_number(s0) + ", " + format_number(s1) +
                      "]; expected 1 exactly when the sun zenith is one value");
  }

  if (meta.generator_version.empty())
    fail(where, "skylut:generator_version: \"\"; expected the skylut version that baked it");
  if (meta.quadrature.empty())
    fail(where, "skylut:quadrature: \"\"; expected the integration rule");
  if (meta.samples <= 0)
    fail(where, "skylut:samples: " + std::to_string(meta.samples) + "; expected > 0");
  if (meta.precision == Precision::float16 && !scattering)
    fail(where, "skylut:precision: half; expected float (transmittance is always FLOAT)");
  return atmosphere;
}

std::size_t pixel_count(const TableMetadata& meta, const std::string& where) {
  const bool scattering = meta.kind == TableKind::scattering;
  const long long w = scattering ? static_cast<long long>(meta.size_nu) * meta.size_mu_s
                                 : static_cast<long long>(meta.size_mu);
  const long long h = scattering ? static_cast<long long>(meta.size_r) * meta.size_mu
                                 : static_cast<long long>(meta.size_r);
  if (w <= 0 || h <= 0) fail(where, "image size: " + std::to_string(w) + " x " +
                                        std::to_string(h) + "; expected positive sizes");
  if (w > INT_MAX || h > INT_MAX)
    fail(where, "image size: " + std::to_string(w) + " x " + std::to_string(h) +
                    "; expected each side <= " + std::to_string(INT_MAX));
  const auto channels = static_cast<unsigned long long>(meta.channel_names().size());
  const auto count = static_cast<unsigned long long>(w) * static_cast<unsigned long long>(h);
  if (count > std::numeric_limits<std::size_t>::max() / (channels * 4))
    fail(where, "image size: " + std::to_string(w) + " x " + std::to_string(h) +
                    "; expected a table that fits in memory");
  return static_cast<std::size_t>(count * channels);
}

void check_finite(const TableMetadata& meta, const float* pixels, const std::string& where) {
  const std::size_t width = static_cast<std::size_t>(meta.width());
  const std::vector<std::string> names = meta.channel_names();
  const std::size_t channels = names.size();
  const std::size_t count = pixel_count(meta, where);
  const bool half = meta.precision == Precision::float16;
  for (std::size_t i = 0; i < count; ++i) {
    const float v = pixels[i];
    const bool bad = !std::isfinite(v) || (half && !Imath::half(v).isFinite());
    if (!bad) continue;
    const std::size_t texel = i / channels;
    const std::size_t c = i % channels;
    std::string what = "texel (x=" + std::to_string(texel % width) +
                       ", y=" + std::to_string(texel / width) + ", channel " + names[c] +
                       "): " + format_number(static_cast<double>(v));
    if (std::isfinite(v)) what += " (overflows half)";
    fail(where, what + "; expected a finite value");
  }
}

bool same_atmosphere(const std::string& json_a, const std::string& json_b) {
  try {
    return atmosphere::parse_atmosphere_json(json_a, "a") == atmosphere::parse_atmosphere_json(json_b, "b");
  } catch (const atmosphere::AtmosphereError&) {
    return false;
  }
}

}  // namespace detail
}  // namespace skylut::lut_formats
