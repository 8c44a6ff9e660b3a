// The verification of tables a bake holds in memory (accuracy::verify_tables on a CPU sampler
// over them, each table first rounded to its stored precision so that the figures are those
// of the files), shared by the directory bake and the error-budget search.
#pragma once

#include <optional>

#include "skylut/atmosphere/atmosphere.hpp"
#include "skylut/generator/generator.hpp"
#include "skylut/lut_formats/lut_file.hpp"

namespace skylut::generator::detail {

// Takes the tables (the sampler owns them afterwards); progress reports stage "verification".
lut_formats::Verification verify_baked_tables(const atmosphere::Atmosphere& atmosphere,
                                              std::optional<lut_formats::Table> transmittance,
                                              std::optional<lut_formats::Table> scattering,
                                              const DirectoryBakeOptions& directory, const BakeProgress& progress);

// The p99 the budget and --max-error judge: radiance (all suns, floor 1e-4 x noon), or
// transmittance where the tables hold no scattering. Relative (0.01 = 1 %).
double judged_p99(const lut_formats::Verification& v);

}  // namespace skylut::generator::detail
