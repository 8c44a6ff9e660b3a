// Baking into a directory without ever losing a good table: all tables are computed in
// memory first, each file is then written atomically (lut::write_table), the manifest last.
#include <system_error>

#include "skylut/generator.hpp"

namespace skylut {
namespace fs = std::filesystem;

namespace {
// A table left in the directory from a bake of another atmosphere would make the directory
// inconsistent once the manifest lists it next to the new one: refuse before any work.
void refuse_stale_table(const fs::path& dir, const char* file, const std::string& atmosphere_json) {
  const fs::path p = dir / file;
  std::error_code ec;
  if (!fs::exists(p, ec)) return;
  lut::TableMetadata meta;
  try {
    meta = lut::read_table_metadata(p);
  } catch (const lut::LutError& e) {
    throw lut::LutError(p.string() + " is not a valid skylut table (" + e.what() +
                        "); remove it or bake it too (--tables)");
  }
  if (meta.atmosphere_json != atmosphere_json)
    throw lut::LutError(p.string() + " was baked for another atmosphere; remove it or bake it "
                        "too (--tables) so the directory stays consistent");
}
}  // namespace

BakeTiming bake_to_directory(const Atmosphere& atmosphere, const BakeOptions& options,
                             const fs::path& dir, const BakeProgress& progress) {
  validate_bake_options(options);
  const std::string atmosphere_json = atmosphere_to_json(atmosphere);
  if (!options.transmittance) refuse_stale_table(dir, lut::kTransmittanceFile, atmosphere_json);
  if (!options.scattering) refuse_stale_table(dir, lut::kScatteringFile, atmosphere_json);

  const OpenClGenerator generator(options.device);
  BakedTables baked = generator.bake(atmosphere, options, progress);

  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw lut::LutError(dir.string() + ": cannot create the output directory: " + ec.message());
  const lut::WriteOptions write{options.compression};
  if (baked.transmittance) lut::write_table(dir / lut::kTransmittanceFile, *baked.transmittance, write);
  if (baked.scattering) lut::write_table(dir / lut::kScatteringFile, *baked.scattering, write);

  lut::Manifest base;
  base.generator_version = baked.transmittance ? baked.transmittance->meta.generator_version
                                               : baked.scattering->meta.generator_version;
  base.atmosphere_json = atmosphere_json;
  base.quadrature = baked.transmittance ? baked.transmittance->meta.quadrature
                                        : baked.scattering->meta.quadrature;
  base.transmittance_samples = options.transmittance_samples;
  base.scattering_samples = options.scattering_samples;
  lut::write_manifest(dir, base);
  return baked.timing;
}

}  // namespace skylut
