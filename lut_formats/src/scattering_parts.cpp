// A scattering table's files (docs/lut_format.md "Files of a baked directory"): one table per
// component with plain R, G, B channels, split when written and merged when read.
#include <string>
#include <vector>

#include "lut_internal.hpp"

namespace skylut::lut_formats {

Table scattering_part(const Table& s, bool rayleigh) {
  if (s.meta.kind != TableKind::scattering || !(rayleigh ? s.meta.rayleigh : s.meta.mie))
    detail::fail(std::string("scattering_part"), std::string("the table has no ") + (rayleigh ? "Rayleigh" : "Mie") +
                                        " component; expected a scattering table holding it");
  const std::size_t texels = static_cast<std::size_t>(s.meta.width()) * s.meta.height();
  const int channels = s.channels();
  const int first = rayleigh ? 0 : (s.meta.rayleigh ? 3 : 0);  // Rayleigh channels come first
  Table part;
  part.meta = s.meta;
  part.meta.rayleigh = rayleigh;
  part.meta.mie = !rayleigh;
  // The folded multiple scattering lives in the Rayleigh values (docs/lut_format.md).
  if (!rayleigh) part.meta.multiple_scattering = "none";
  part.meta.content_hash.clear();
  part.pixels.resize(texels * 3);
  for (std::size_t i = 0; i < texels; ++i)
    for (int c = 0; c < 3; ++c) part.pixels[i * 3 + c] = s.pixels[i * channels + first + c];
  return part;
}

std::vector<Table> scattering_parts(const Table& s) {
  std::vector<Table> parts;
  for (const bool rayleigh : {true, false})
    if (rayleigh ? s.meta.rayleigh : s.meta.mie) parts.push_back(scattering_part(s, rayleigh));
  return parts;
}

const char* scattering_part_file(const TableMetadata& part) {
  return part.rayleigh ? kScatteringRayleighFile : kScatteringMieFile;
}

Table merge_scattering_parts(const Table* rayleigh, const Table* mie, const std::string& where) {
  if (!rayleigh && !mie) detail::fail(where, "no scattering file; expected scattering_rayleigh.exr and/or scattering_mie.exr");
  if (!rayleigh) return *mie;
  if (!mie) return *rayleigh;
  const TableMetadata& a = rayleigh->meta;
  const TableMetadata& b = mie->meta;
  // Everything but the component and the hash: the two files of one bake.
  TableMetadata b_as_a = b;
  b_as_a.rayleigh = a.rayleigh;
  b_as_a.mie = a.mie;
  b_as_a.content_hash = a.content_hash;
  const bool same = a.size_r == b.size_r && a.size_mu == b.size_mu && a.size_mu_s == b.size_mu_s &&
                    a.size_nu == b.size_nu && a.mu_s_min == b.mu_s_min && a.altitude_min_m == b.altitude_min_m &&
                    a.altitude_top_m() == b.altitude_top_m() && a.sun_zenith_min_deg == b.sun_zenith_min_deg &&
                    a.sun_zenith_max_deg == b.sun_zenith_max_deg && a.profile_json == b.profile_json &&
                    a.atmosphere_json == b.atmosphere_json && a.generator_version == b.generator_version &&
                    a.quadrature == b.quadrature && a.samples == b.samples && a.precision == b.precision;
  if (!same)
    detail::fail(where, std::string(kScatteringRayleighFile) + " and " + kScatteringMieFile +
                            " disagree on their sizes, domain, atmosphere, precision or bake; expected the two "
                            "components of one bake");
  Table out;
  out.meta = a;
  out.meta.rayleigh = out.meta.mie = true;
  const std::size_t texels = static_cast<std::size_t>(a.width()) * a.height();
  out.pixels.resize(texels * 6);
  for (std::size_t i = 0; i < texels; ++i)
    for (int c = 0; c < 3; ++c) {
      out.pixels[i * 6 + c] = rayleigh->pixels[i * 3 + c];
      out.pixels[i * 6 + 3 + c] = mie->pixels[i * 3 + c];
    }
  return out;
}

namespace detail {

const std::vector<TableFileName>& table_file_names() {
  static const std::vector<TableFileName> names = {
      {TableKind::transmittance, kTransmittanceFile, "transmittance", ""},
      {TableKind::scattering, kScatteringRayleighFile, "scattering_rayleigh", "rayleigh"},
      {TableKind::scattering, kScatteringMieFile, "scattering_mie", "mie"},
  };
  return names;
}

nlohmann::ordered_json metadata_fields(const TableMetadata& m) {
  nlohmann::ordered_json j;
  j["schema_version"] = m.schema_version;
  j["table"] = to_string(m.kind);
  j["size_r"] = m.size_r;
  j["size_mu"] = m.size_mu;
  if (m.kind == TableKind::scattering) {
    j["size_mu_s"] = m.size_mu_s;
    j["size_nu"] = m.size_nu;
    j["mu_s_min"] = m.mu_s_min;
    j["altitude_min_m"] = m.altitude_min_m;
    j["altitude_max_m"] = m.altitude_top_m();
    j["sun_zenith_min_deg"] = m.sun_zenith_min_deg;
    j["sun_zenith_max_deg"] = m.sun_zenith_max_deg;
    j["components"] = m.components();
    if (m.multiple_scattering != "none") j["multiple_scattering"] = m.multiple_scattering;
  }
  j["bottom_radius_m"] = m.bottom_radius_m;
  j["top_radius_m"] = m.top_radius_m;
  j["mapping"] = m.mapping;
  j["mapping_version"] = m.mapping_version;
  j["generator_version"] = m.generator_version;
  j["quadrature"] = m.quadrature;
  j["samples"] = m.samples;
  j["precision"] = to_string(m.precision);
  j["row_order"] = kRowOrder;
  j["content_hash"] = m.content_hash;
  return j;
}

std::string metadata_json(const TableMetadata& m, const std::string& content_hash) {
  nlohmann::ordered_json j = metadata_fields(m);
  j["content_hash"] = content_hash;  // in its place: the key exists
  return j.dump();  // doubles written to round-trip exactly
}

}  // namespace detail
}  // namespace skylut::lut_formats
