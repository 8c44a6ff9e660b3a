// A bake's stage progress (the generator's "transmittance", "scattering" fractions) as the
// fraction of the whole bake, for ProgressReporter: `skylut bake` and `skylut render`'s
// in-memory bake.
#pragma once

#include <string>

#include "skylut/generator/generator.hpp"
#include "skylut/cli/progress_reporter.hpp"

namespace skylut::cli {

// Lines "TEXT_PREFIXSTAGE NN %" (the stage's own percentage); `reporter` must outlive the bake.
generator::BakeProgress bake_progress(ProgressReporter& reporter, const generator::BakeOptions& options, const std::string& text_prefix = "");

}  // namespace skylut::cli
