// The whole-frame benchmark behind `skylut bench --frames` (docs/benchmarks.md "Whole frames"):
// what an engine pays per frame for the sky pass with each runtime path, on the Vulkan device
// (GPU timestamps), and what it loses against the reference. Per view and image size: the
// sky-view texture (build + per-pixel pass), the per-pixel tables and the 16 x 8 ray-march; and
// what the multiple component adds to the first two.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "skylut/atmosphere/atmosphere.hpp"

namespace skylut::bench {

// One row of DIR/frames.json (public contract: the fields below keep their names).
struct FrameRow {
  std::string method;    // "skyview", "lut" (per-pixel tables), "raymarch"
  std::string config;    // skyview: the texture's texels "50x158"; lut: "hardware"; raymarch: "16x8"
  std::string view;      // "noon", "sunset", "10km", "space"
  int width = 0, height = 0;  // image, pixels
  // GPU time, milliseconds, medians over the timing rounds: the whole sky pass = build + pixel.
  double frame_ms = 0, build_ms = 0, pixel_ms = 0;
  // Sky radiance (no sun disc; every view has the sun up) against the reference over a fixed
  // subsample of the frame's pixels, floored relative error (docs/accuracy.md).
  double rel_err_median = 0, rel_err_p99 = 0, rel_err_max = 0;
  int refinement = 0;        // skyview: runtime_cpp::skyview_size's; 0 otherwise
  std::size_t error_pixels = 0;  // pixels in the subsample
};

struct FrameBenchOptions {
  bool quick = false;      // one small image size and two views: a check that it runs
  int repetitions = 3;     // timed dispatches per pass (the median is kept)
  std::string opencl_device;
  double tolerance = 1e-8;  // of the reference
  unsigned threads = 0;     // of the reference, 0: all cores
  std::function<void(const std::string&)> progress;  // one line, no newline
};

// What the multiple component costs per frame: a path of the runtime timed on tables baked with
// `--multiple-scattering approx` (the runtime's cost is the same for `orders`) beside the same
// path on the default tables, in the same run. DIR/frames_run.json "multiple_scattering".
struct MultipleScatteringFrameRow {
  std::string method;  // "skyview" (at the default refinement) or "lut"
  std::string config;  // as FrameRow's
  std::string view;
  int width = 0, height = 0;
  double frame_ms = 0, build_ms = 0, pixel_ms = 0;  // with the multiple component, medians
  double single_frame_ms = 0;  // the same path's frame on the default tables (the FrameRow's)
};

struct FrameBench {
  std::string date_utc, atmosphere, opencl_device, vulkan_device, vulkan_driver, tables;
  bool quick = false;
  int repetitions = 0;
  double wall_s = 0;
  std::vector<FrameRow> rows;
  std::vector<MultipleScatteringFrameRow> multiple_scattering;
};

// Bakes the default tables in memory (OpenCL), then measures every row. Throws GeneratorError,
// vulkan::VulkanUnavailable, ...
FrameBench run_frame_bench(const atmosphere::Atmosphere& atmosphere, const FrameBenchOptions& options);

std::string frames_json(const FrameBench& bench);      // DIR/frames.json: the list of rows
std::string frames_run_json(const FrameBench& bench);  // DIR/frames_run.json: devices, date, targets
std::string frames_markdown(const FrameBench& bench);  // DIR/frames.md: the tables and the targets

}  // namespace skylut::bench
