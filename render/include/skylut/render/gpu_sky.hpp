// The GLSL runtime (runtime_glsl/) evaluated on a Vulkan device (lavapipe here; any Vulkan
// 1.1 device): the view rays of `skylut render`, the lavapipe validation and the GPU cost
// benchmarks all go through this one compute shader (render/shaders/sky_queries.comp).
#pragma once

#include <array>
#include <map>
#include <optional>
#include <vector>

#include "skylut/runtime_cpp/aerial.hpp"
#include "skylut/runtime_cpp/engine_tables.hpp"
#include "skylut/runtime_cpp/skyview.hpp"
#include "skylut/vulkan/vulkan_compute.hpp"

namespace skylut::render {

enum class Method {
  lut,         // the tables, hardware filtering (8-bit weights on real GPUs, exact on lavapipe)
  lut_manual,  // the tables, SKYLUT_MANUAL_FILTERING (texelFetch + mix: exact weights anywhere)
  raymarch,    // skylut_raymarch_radiance, view_steps x light_steps
  skyview,     // the sky-view texture (skylut_skyview.glsl): one build per camera altitude and sun,
               // then skylut_skyview_radiance per ray; sky rays of one camera and sun only
  irradiance,  // skylut_sky_irradiance(_node) / skylut_sun_irradiance_on of a surface: SkyQuery's
               // mu is the normal's zenith cosine, nu its cosine with the sun, ground_albedo the
               // ground's; SkyResult's radiance is the sky's irradiance (or the slot's term),
               // transmittance the sun's
  aerial,      // the aerial-perspective volume (skylut_aerial.glsl): one build per camera
               // altitude and sun, then skylut_aerial_radiance per point; points at a distance
               // from one camera inside the atmosphere and one sun only
};
const char* to_string(Method method);  // "lut", "lut-manual", "raymarch", "skyview", "aerial", "irradiance"

// A distance this large means the whole view ray (sky); smaller: aerial perspective.
inline constexpr float kWholeRay = 1e30f;

struct SkyQuery {
  float altitude_m = 0;  // camera altitude above the ground
  float mu = 1;          // cosine of the view zenith angle
  float mu_s = 1;        // cosine of the sun zenith angle
  float nu = 1;          // cosine of the view-sun angle
  float distance_m = kWholeRay;
  std::array<float, 3> ground_albedo{};  // Method::irradiance only
  // Method::irradiance: >= 0 evaluates skylut_sky_irradiance_node of this slot alone (sum the
  // slots 0 .. irradiance_slots() - 1 for the irradiance); -1 the whole skylut_sky_irradiance.
  int irradiance_slot = -1;
};
// SKYLUT_IRRADIANCE_SLOTS of the runtime's default rule.
int irradiance_slots();

struct SkyResult {
  std::array<float, 3> transmittance{};  // camera to the end of the ray (or to the point)
  std::array<float, 3> radiance{};       // rayleigh + mie (+ the sun disc if asked)
  std::array<float, 3> rayleigh{}, mie{};  // sky rays with the tables only; else 0
  bool hits_ground = false;              // sky rays with the tables only
};

// The sky-view size runtime_cpp::skyview_size(params, 2) gives: each of the table's intervals
// cut in two (accuracy and cost of 1, 2, 4: docs/benchmarks.md "Whole frames").
inline constexpr int kDefaultSkyViewRefinement = 2;

struct QueryOptions {
  Method method = Method::lut;
  int view_steps = 16, light_steps = 8;  // ray-march only (Smutny 2021's 16 x 8)
  bool sun_disc = false;                 // add skylut_sun_disc_radiance to sky rays
  bool radiance_only = false;            // write only the radiance (what a renderer needs)
  int repetitions = 1;                   // timed dispatches (GPU cost benchmarks)
  int skyview_refinement = kDefaultSkyViewRefinement;  // skyview only: runtime_cpp::skyview_size
  // skyview only: build the texture even if the one held is for this camera and sun (each
  // frame of a benchmark pays for its build); timed over `repetitions` like the per-ray pass.
  bool rebuild_skyview = false;
  // Compile with SKYLUT_COMPENSATED_GROUND: distances to the ground as the CPU sampler computes
  // them (shared_math ray_sphere.glsl); off by default, as in an engine's include.
  bool compensated_ground = false;
};

struct QueryRun {
  std::vector<SkyResult> results;
  vulkan::DispatchResult timing;  // of the evaluation shader alone
  // skyview: the build of the sky-view texture (skyview_build.comp), when this run built it
  // (the first run for a camera altitude, sun and size; later runs reuse it: built false).
  bool skyview_built = false;
  vulkan::DispatchResult build_timing;
  runtime_cpp::SkyViewSize skyview_size;
  // aerial: the build of the aerial-perspective volume (aerial_build.comp), when this run built
  // it (as for the sky-view: later runs for the same block reuse it).
  bool aerial_built = false;
  vulkan::DispatchResult aerial_build_timing;
};

class GpuSky {
 public:
  // The textures are uploaded on each run (ComputeContext has no persistent resources); an
  // EngineTables without tables still serves the ray-march.
  GpuSky(vulkan::ComputeContext& context, runtime_cpp::EngineTables tables);

  QueryRun evaluate(const std::vector<SkyQuery>& queries, const QueryOptions& options);

  // The aerial-perspective volume's shape for Method::aerial (validated here; default
  // runtime_cpp::AerialVolumeShape{}); the next aerial run builds the volume in it.
  void set_aerial_shape(const runtime_cpp::AerialVolumeShape& shape);
  const runtime_cpp::AerialVolumeShape& aerial_shape() const { return aerial_shape_; }

  const runtime_cpp::EngineTables& tables() const { return tables_; }
  vulkan::ComputeContext& context() { return context_; }

 private:
  const std::vector<std::uint32_t>& program(Method method, bool compensated_ground);
  const std::vector<std::uint32_t>& skyview_build_program();
  // Builds the sky-view texture for `block` unless the one held is for the same block.
  void build_skyview(const runtime_cpp::SkylutSkyViewBlock& block, int repetitions, QueryRun& run);
  const std::vector<std::uint32_t>& aerial_build_program();
  // Builds the aerial-perspective volume for `block` unless the one held is for the same block.
  void build_aerial(const runtime_cpp::SkylutAerialBlock& block, int repetitions, QueryRun& run);
  runtime_cpp::AerialVolumeShape aerial_shape_;
  std::optional<vulkan::Texture> aerial_texture_;  // binding 9, for aerial_block_
  runtime_cpp::SkylutAerialBlock aerial_block_{};
  std::vector<std::uint32_t> aerial_build_program_;
  vulkan::ComputeContext& context_;
  std::optional<vulkan::Texture> skyview_texture_;  // binding 7, for skyview_block_
  runtime_cpp::SkylutSkyViewBlock skyview_block_{};
  std::vector<std::uint32_t> skyview_build_program_;
  runtime_cpp::EngineTables tables_;
  std::vector<vulkan::Texture> textures_;
  std::map<std::pair<Method, bool>, std::vector<std::uint32_t>> programs_;
};

}  // namespace skylut::render
