// `skylut check DIR`: the manifest, the files it lists and the tables in them agree.
#include <optional>
#include <string>

#include "lut_internal.hpp"

namespace skylut::lut_formats {
namespace {

namespace fs = std::filesystem;
using detail::fail;
using detail::quote;

void check_same_int(const std::string& where, const char* attribute, int file_value,
                    int listed, const std::string& manifest_field) {
  if (file_value != listed)
    fail(where, std::string(attribute) + ": " + std::to_string(file_value) + "; expected " +
                    std::to_string(listed) + " (skylut.json " + manifest_field + ")");
}

}  // namespace

void check_directory(const fs::path& dir) { (void)load_directory(dir); }

BakedDirectory load_directory(const fs::path& dir) {
  BakedDirectory out;
  out.manifest = read_manifest(dir);
  const Manifest& manifest = out.manifest;
  std::optional<Table> rayleigh, mie, multiple;  // the scattering table's files
  for (const ManifestEntry& entry : manifest.tables) {
    const fs::path file = dir / entry.file;
    const std::string where = file.string();
    const std::string listed = std::string("tables.") + fs::path(entry.file).stem().string();
    std::error_code ec;
    if (!fs::exists(file, ec))
      fail(where, "missing; expected the file listed in skylut.json " + listed);
    if (!fs::is_regular_file(file, ec)) fail(where, "not a regular file; expected a table file");
    const std::uintmax_t bytes = fs::file_size(file, ec);
    if (ec) fail(where, "cannot read the file size: " + ec.message());
    if (bytes != entry.bytes)
      fail(where, "size: " + std::to_string(bytes) + " bytes; expected " +
                      std::to_string(entry.bytes) + " bytes (skylut.json " + listed +
                      ".bytes): the file changed after baking");
    const std::string sha = file_sha256(file);
    if (sha != entry.sha256)
      fail(where, "sha256: " + sha + "; expected " + entry.sha256 + " (skylut.json " + listed +
                      ".sha256): the file changed after baking");

    Table table = read_table(file);
    const TableMetadata& meta = table.meta;
    if (meta.kind != entry.kind)
      fail(where, std::string("skylut:table: ") + to_string(meta.kind) + "; expected " +
                      to_string(entry.kind) + " (skylut.json " + listed + ")");
    check_same_int(where, "skylut:size_r", meta.size_r, entry.meta.size_r, listed + ".sizes.r");
    check_same_int(where, "skylut:size_mu", meta.size_mu, entry.meta.size_mu,
                   listed + ".sizes.mu");
    if (meta.kind == TableKind::scattering) {
      check_same_int(where, "skylut:size_mu_s", meta.size_mu_s, entry.meta.size_mu_s,
                     listed + ".sizes.mu_s");
      check_same_int(where, "skylut:size_nu", meta.size_nu, entry.meta.size_nu,
                     listed + ".sizes.nu");
      if (meta.mu_s_min != entry.meta.mu_s_min)
        fail(where, "skylut:mu_s_min: " + detail::format_number(meta.mu_s_min) +
                        "; expected " + detail::format_number(entry.meta.mu_s_min) +
                        " (skylut.json " + listed + ".mu_s_min)");
      if (meta.altitude_min_m != entry.meta.altitude_min_m ||
          meta.altitude_top_m() != entry.meta.altitude_top_m() ||
          meta.sun_zenith_min_deg != entry.meta.sun_zenith_min_deg ||
          meta.sun_zenith_max_deg != entry.meta.sun_zenith_max_deg)
        fail(where, "skylut:altitude_*_m / skylut:sun_zenith_*_deg: the domain differs from skylut.json " +
                        listed + ".domain");
      if (meta.components() != entry.meta.components())
        fail(where, "skylut:components: " + quote(meta.components()) + "; expected " +
                        quote(entry.meta.components()) + " (skylut.json " + listed + ".components)");
      if (meta.multiple_scattering != entry.meta.multiple_scattering)
        fail(where, "skylut:multiple_scattering: " + quote(meta.multiple_scattering) + "; expected " +
                        quote(entry.meta.multiple_scattering) + " (skylut.json " + listed + ".multiple_scattering)");
    }
    if (meta.precision != entry.meta.precision)
      fail(where, std::string("skylut:precision: ") + to_string(meta.precision) +
                      "; expected " + to_string(entry.meta.precision) + " (skylut.json " +
                      listed + ".precision)");
    if (meta.content_hash != entry.meta.content_hash)
      fail(where, "skylut:content_hash: " + meta.content_hash + "; expected " +
                      entry.meta.content_hash + " (skylut.json " + listed + ".content_hash)");
    detail::check_agrees_with_manifest(manifest, meta, where);
    if (entry.kind == TableKind::transmittance) out.transmittance = std::move(table);
    else (meta.rayleigh ? rayleigh : meta.mie ? mie : multiple) = std::move(table);
  }
  if (rayleigh || mie || multiple)
    out.scattering = merge_scattering_parts(rayleigh ? &*rayleigh : nullptr, mie ? &*mie : nullptr,
                                            multiple ? &*multiple : nullptr, dir.string());
  // "The manifest lists what is there": a table file it does not list is stale.
  std::error_code ec;
  if (fs::exists(dir / kScatteringFile, ec))
    fail(dir / kScatteringFile, "a schema 1 table (Rayleigh and Mie in one file), not part of this layout; "
                                "re-bake the directory with this version's `skylut bake` (or remove the file)");
  for (const auto& name : detail::table_file_names()) {
    bool listed = false;
    for (const ManifestEntry& entry : manifest.tables) listed = listed || entry.file == name.file;
    if (!listed && fs::exists(dir / name.file, ec))
      fail(dir / name.file, std::string("present but not listed in skylut.json; expected tables.") + name.key +
                                " to list it (or no such file)");
  }
  return out;
}

}  // namespace skylut::lut_formats
