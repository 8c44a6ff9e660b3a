// A scattering table's files (docs/lut_format.md "Files of a baked directory"): one table per
// component (Rayleigh, Mie, multiple scattering) with plain R, G, B channels, split when written
// and merged when read.
#include <string>
#include <vector>

#include "lut_internal.hpp"

namespace skylut::lut_formats {

const char* to_string(ScatteringComponent c) {
  switch (c) {
    case ScatteringComponent::rayleigh: return "rayleigh";
    case ScatteringComponent::mie: return "mie";
    case ScatteringComponent::multiple: return "multiple";
  }
  return "?";
}

bool holds(const TableMetadata& s, ScatteringComponent c) {
  return s.kind == TableKind::scattering && (c == ScatteringComponent::rayleigh ? s.rayleigh
                                             : c == ScatteringComponent::mie    ? s.mie
                                                                                : s.multiple);
}

int first_channel(const TableMetadata& s, ScatteringComponent c) {
  // Channels in component order (TableMetadata::channel_names).
  const int before = c == ScatteringComponent::rayleigh ? 0
                     : c == ScatteringComponent::mie    ? int(s.rayleigh)
                                                        : int(s.rayleigh) + int(s.mie);
  return 3 * before;
}

Table scattering_part(const Table& s, ScatteringComponent component) {
  if (!holds(s.meta, component))
    detail::fail(std::string("scattering_part"), std::string("the table has no ") + to_string(component) +
                                                     " component; expected a scattering table holding it");
  const std::size_t texels = static_cast<std::size_t>(s.meta.width()) * s.meta.height();
  const int channels = s.channels();
  const int first = first_channel(s.meta, component);
  Table part;
  part.meta = s.meta;
  part.meta.rayleigh = component == ScatteringComponent::rayleigh;
  part.meta.mie = component == ScatteringComponent::mie;
  part.meta.multiple = component == ScatteringComponent::multiple;
  // The method belongs to the multiple component; the other parts hold single scattering.
  if (!part.meta.multiple) part.meta.multiple_scattering = "none";
  part.meta.content_hash.clear();
  part.pixels.resize(texels * 3);
  for (std::size_t i = 0; i < texels; ++i)
    for (int c = 0; c < 3; ++c) part.pixels[i * 3 + c] = s.pixels[i * channels + first + c];
  return part;
}

std::vector<Table> scattering_parts(const Table& s) {
  std::vector<Table> parts;
  for (const auto c : {ScatteringComponent::rayleigh, ScatteringComponent::mie, ScatteringComponent::multiple})
    if (holds(s.meta, c)) parts.push_back(scattering_part(s, c));
  return parts;
}

const char* scattering_part_file(ScatteringComponent c) {
  return c == ScatteringComponent::rayleigh ? kScatteringRayleighFile
         : c == ScatteringComponent::mie    ? kScatteringMieFile
                                            : kScatteringMultipleFile;
}

const char* scattering_part_file(const TableMetadata& part) {
  return scattering_part_file(part.rayleigh ? ScatteringComponent::rayleigh
                              : part.mie    ? ScatteringComponent::mie
                                            : ScatteringComponent::multiple);
}

Table merge_scattering_parts(const Table* rayleigh, const Table* mie, const Table* multiple, const std::string& where) {
  const Table* parts[3] = {rayleigh, mie, multiple};
  const Table* first = rayleigh ? rayleigh : mie ? mie : multiple;
  if (!first)
    detail::fail(where, "no scattering file; expected scattering_rayleigh.exr and/or scattering_mie.exr (and scattering_multiple.exr)");
  if (multiple && !rayleigh)
    detail::fail(where, std::string(kScatteringMultipleFile) + " without " + kScatteringRayleighFile +
                            "; expected the multiple scattering beside the Rayleigh component it was baked with");
  const TableMetadata& a = first->meta;
  for (const Table* p : parts) {
    if (!p || p == first) continue;
    const TableMetadata& b = p->meta;
    // Everything but the component, the method and the hash: the files of one bake.
    const bool same = a.size_r == b.size_r && a.size_mu == b.size_mu && a.size_mu_s == b.size_mu_s &&
                      a.size_nu == b.size_nu && a.mu_s_min == b.mu_s_min && a.altitude_min_m == b.altitude_min_m &&
                      a.altitude_top_m() == b.altitude_top_m() && a.sun_zenith_min_deg == b.sun_zenith_min_deg &&
                      a.sun_zenith_max_deg == b.sun_zenith_max_deg && a.profile_json == b.profile_json &&
                      a.atmosphere_json == b.atmosphere_json && a.generator_version == b.generator_version &&
                      a.quadrature == b.quadrature && a.samples == b.samples && a.precision == b.precision;
    if (!same)
      detail::fail(where, std::string(scattering_part_file(a)) + " and " + scattering_part_file(b) +
                              " disagree on their sizes, domain, atmosphere, precision or bake; expected the "
                              "components of one bake");
  }
  int count = 0;
  for (const Table* p : parts) count += p ? 1 : 0;
  if (count == 1) return *first;
  Table out;
  out.meta = a;
  out.meta.rayleigh = rayleigh != nullptr;
  out.meta.mie = mie != nullptr;
  out.meta.multiple = multiple != nullptr;
  out.meta.multiple_scattering = multiple ? multiple->meta.multiple_scattering : "none";
  const std::size_t texels = static_cast<std::size_t>(a.width()) * a.height();
  const int channels = 3 * count;
  out.pixels.resize(texels * channels);
  int offset = 0;
  for (const Table* p : parts) {
    if (!p) continue;
    for (std::size_t i = 0; i < texels; ++i)
      for (int c = 0; c < 3; ++c) out.pixels[i * channels + offset + c] = p->pixels[i * 3 + c];
    offset += 3;
  }
  return out;
}

namespace detail {

const std::vector<TableFileName>& table_file_names() {
  static const std::vector<TableFileName> names = {
      {TableKind::transmittance, kTransmittanceFile, "transmittance", ""},
      {TableKind::scattering, kScatteringRayleighFile, "scattering_rayleigh", "rayleigh"},
      {TableKind::scattering, kScatteringMieFile, "scattering_mie", "mie"},
      {TableKind::scattering, kScatteringMultipleFile, "scattering_multiple", "multiple"},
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
