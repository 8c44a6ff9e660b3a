// Baking into a directory without ever losing a good table: all tables are computed in
// memory first, each file is then written atomically (lut_formats::write_table), the manifest last.
#include <system_error>

#include "skylut/generator/generator.hpp"
#include "skylut/version.hpp"

namespace skylut::generator {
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
  lut_formats::TableMetadata meta;
  try {
    meta = lut_formats::read_table_metadata(p);
  } catch (const lut_formats::LutError& e) {
    throw lut_formats::LutError(p.string() + " is not a valid skylut table (" + e.what() +
                        "); remove it or bake it too (--tables)");
  }
  const char* what = meta.atmosphere_json != atmosphere_json   ? "another atmosphere"
                     : meta.generator_version != kVersion       ? "another skylut version"
                     : meta.quadrature != quadrature            ? "another quadrature rule"
                     : !lut_formats::compatible_profiles(meta.profile_json, profile_json) ? "another scene profile"
                                                                : nullptr;
  if (what)
    throw lut_formats::LutError(p.string() + " was baked for " + std::string(what) +
                        "; remove it or bake it too (--tables) so the directory stays consistent");
  return meta.samples;
}
}  // namespace

BakeTiming bake_to_directory(const atmosphere::Atmosphere& atmosphere, const BakeOptions& options,
                             const fs::path& dir, const BakeProgress& progress) {
  validate_bake_options(options);
  const std::string atmosphere_json = atmosphere::atmosphere_to_json(atmosphere);
  const int kept_transmittance_samples =
      options.transmittance ? 0 : kept_table_samples(dir, lut_formats::kTransmittanceFile, atmosphere_json, kQuadratureRule, options.profile_json);
  const int kept_scattering_samples =
      options.scattering ? 0 : kept_table_samples(dir, lut_formats::kScatteringFile, atmosphere_json, kQuadratureRule, options.profile_json);

  const OpenClGenerator generator(options.device);
  BakedTables baked = generator.bake(atmosphere, options, progress);

  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw lut_formats::LutError(dir.string() + ": cannot create the output directory: " + ec.message());
  const lut_formats::WriteOptions write{options.compression};
  if (baked.transmittance) lut_formats::write_table(dir / lut_formats::kTransmittanceFile, *baked.transmittance, write);
  if (baked.scattering) lut_formats::write_table(dir / lut_formats::kScatteringFile, *baked.scattering, write);

  lut_formats::Manifest base;
  base.generator_version = kVersion;
  base.atmosphere_json = atmosphere_json;
  base.quadrature = kQuadratureRule;
  // The profile, its tables being what the directory now holds (baked now or kept).
  base.profile_json = options.profile_json;
  if (!options.profile_json.empty()) {
    scene_profiles::SceneProfile p = scene_profiles::parse_profile_json(options.profile_json, "the bake's profile");
    p.transmittance = options.transmittance || kept_transmittance_samples > 0;
    p.scattering = options.scattering || kept_scattering_samples > 0;
    base.profile_json = scene_profiles::profile_to_json(p);
  }
  // A table kept from an earlier bake keeps its own sample count in the manifest.
  base.transmittance_samples = options.transmittance ? options.transmittance_samples : kept_transmittance_samples;
  base.scattering_samples = options.scattering ? options.scattering_samples : kept_scattering_samples;
  base.warnings = baked.timing.warnings;  // recorded, so that info and check can show them
  lut_formats::write_manifest(dir, base);
  return baked.timing;
}

}  // namespace skylut::generator
