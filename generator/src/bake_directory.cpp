// Baking into a directory without ever losing a good table: all tables are computed in
// memory first, each file is then written atomically (lut::write_table), the manifest last.
#include <system_error>

#include "skylut/generator.hpp"
#include "skylut/version.hpp"

namespace skylut {
namespace fs = std::filesystem;

namespace {
// A table left in the directory by another bake would make it inconsistent once the manifest
// lists it next to the new one: it must be of the same atmosphere, generator version and
// quadrature rule, or the bake is refused before any work. Returns its sample count (0 if
// there is no such table).
int kept_table_samples(const fs::path& dir, const char* file, const std::string& atmosphere_json,
                       const char* quadrature, const std::string& profile_json) {
  const fs::path p = dir / file;
  std::error_code ec;
  if (!fs::exists(p, ec)) return 0;
  lut::TableMetadata meta;
  try {
    meta = lut::read_table_metadata(p);
  } catch (const lut::LutError& e) {
    throw lut::LutError(p.string() + " is not a valid skylut table (" + e.what() +
                        "); remove it or bake it too (--tables)");
  }
  const char* what = meta.atmosphere_json != atmosphere_json   ? "another atmosphere"
                     : meta.generator_version != kVersion       ? "another skylut version"
                     : meta.quadrature != quadrature            ? "another quadrature rule"
                     : !lut::compatible_profiles(meta.profile_json, profile_json) ? "another scene profile"
                                                                : nullptr;
  if (what)
    throw lut::LutError(p.string() + " was baked for " + std::string(what) +
                        "; remove it or bake it too (--tables) so the directory stays consistent");
  return meta.samples;
}
}  // namespace

BakeTiming bake_to_directory(const Atmosphere& atmosphere, const BakeOptions& options,
                             const fs::path& dir, const BakeProgress& progress) {
  validate_bake_options(options);
  const std::string atmosphere_json = atmosphere_to_json(atmosphere);
  const int kept_transmittance_samples =
      options.transmittance ? 0 : kept_table_samples(dir, lut::kTransmittanceFile, atmosphere_json, kQuadratureRule, options.profile_json);
  const int kept_scattering_samples =
      options.scattering ? 0 : kept_table_samples(dir, lut::kScatteringFile, atmosphere_json, kQuadratureRule, options.profile_json);

  const OpenClGenerator generator(options.device);
  BakedTables baked = generator.bake(atmosphere, options, progress);

  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw lut::LutError(dir.string() + ": cannot create the output directory: " + ec.message());
  const lut::WriteOptions write{options.compression};
  if (baked.transmittance) lut::write_table(dir / lut::kTransmittanceFile, *baked.transmittance, write);
  if (baked.scattering) lut::write_table(dir / lut::kScatteringFile, *baked.scattering, write);

  lut::Manifest base;
  base.generator_version = kVersion;
  base.atmosphere_json = atmosphere_json;
  base.quadrature = kQuadratureRule;
  // The profile, its tables being what the directory now holds (baked now or kept).
  base.profile_json = options.profile_json;
  if (!options.profile_json.empty()) {
    lut::SceneProfile p = lut::parse_profile_json(options.profile_json, "the bake's profile");
    p.transmittance = options.transmittance || kept_transmittance_samples > 0;
    p.scattering = options.scattering || kept_scattering_samples > 0;
    base.profile_json = lut::profile_to_json(p);
  }
  // A table kept from an earlier bake keeps its own sample count in the manifest.
  base.transmittance_samples = options.transmittance ? options.transmittance_samples : kept_transmittance_samples;
  base.scattering_samples = options.scattering ? options.scattering_samples : kept_scattering_samples;
  lut::write_manifest(dir, base);
  return baked.timing;
}

}  // namespace skylut
