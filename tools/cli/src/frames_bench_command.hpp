// `skylut bench --frames` (docs/cli.md, docs/benchmarks.md "Whole frames").
#pragma once

#include <ostream>

#include "skylut/atmosphere/atmosphere.hpp"
#include "skylut/cli/cli_commands.hpp"

namespace skylut::cli {

// Writes DIR/frames.json, DIR/frames_run.json and DIR/frames.md (together or not at all); with
// --docs, rewrites the document's section between the frames markers. Options already checked
// by run_bench: the atmosphere, the repetitions' range, the tolerance. Timed dispatches per pass:
// --repetitions, default 3 (--quick 2): a 1920x1080 per-pixel pass takes seconds on lavapipe.
void run_frames_bench(const BenchOptions& options, const atmosphere::Atmosphere& atmosphere,
                      std::ostream& out, std::ostream& err);

}  // namespace skylut::cli
