// The ray-march's step bound (skylut/render/raymarch_limits.hpp): Mesa's gallivm loop counter measured
// on the device against a model of it, the GLSL ray-march at the largest steps the bound allows
// against the double reference, and the steps beyond it refused by GpuSky, `skylut render
// --steps` and `skylut bench --configs`. The device tests skip without Vulkan; the counter test
// also on devices other than Mesa's llvmpipe, which have no such counter.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli_harness.hpp"
#include "skylut/runtime_cpp/engine_tables.hpp"
#include "skylut/render/gpu_sky.hpp"
#include "skylut/render/raymarch_limits.hpp"
#include "skylut/reference/reference.hpp"
#include "skylut/vulkan/vulkan_compute.hpp"

namespace {
using namespace skylut;
using skylut::test::contains;

std::optional<vulkan::ComputeContext> try_context(std::string& why) {
  try {
    return vulkan::ComputeContext::create();
  } catch (const vulkan::VulkanUnavailable& e) {
    why = e.what();
    return std::nullopt;
  }
}

// GTEST_SKIP must run in the test body itself, hence a macro.
#define REQUIRE_VULKAN(ctx)                                   \
  std::string ctx##_why;                                      \
  std::optional<vulkan::ComputeContext> ctx = try_context(ctx##_why); \
  if (!ctx) GTEST_SKIP() << "no Vulkan device: " << ctx##_why

// Two nested loops shaped like skylut_raymarch_radiance's (uniform bounds, the inner one inside
// a branch, as the shadow test puts it), counting the iterations that ran; the hash keeps the
// compiler from replacing the inner loop by its closed form.
constexpr const char* kNestedLoops = R"(#version 450
layout(local_size_x = 1) in;
layout(std140, binding = 0) uniform Job { ivec4 job; };  // x: outer, y: inner iterations
layout(std430, binding = 1) buffer Done { uint done[]; };  // inner, outer, hash
void main()
{
    uint inner = 0u, outer = 0u, hash = 2166136261u;
    for (int i = 0; i < job.x; ++i) {
        if (job.z == 0) {
            for (int j = 0; j < job.y; ++j) {
                inner += 1u;
                hash = (hash ^ uint(j)) * 16777619u;
            }
        }
        outer += 1u;
    }
    done[0] = inner;
    done[1] = outer;
    done[2] = hash;
}
)";

struct Counts {
  std::int64_t inner = 0, outer = 0;
};

// gallivm's counter (lp_exec_endloop): every pass of every loop, the last one that only tests
// the condition included, decrements it; a loop goes on only while it is > 0.
Counts gallivm_model(std::int64_t outer_n, std::int64_t inner_n) {
  std::int64_t counter = render::kGallivmLoopPassLimit;
  Counts c;
  for (std::int64_t i = 0;;) {  // one pass of the outer loop
    const bool outer_runs = i < outer_n;
    if (outer_runs) {
      for (std::int64_t j = 0;;) {  // one pass of the inner loop
        const bool inner_runs = j < inner_n;
        if (inner_runs) ++c.inner, ++j;
        if (--counter <= 0 || !inner_runs) break;
      }
      ++c.outer, ++i;  // the rest of the outer pass runs even when the inner loop was cut
    }
    if (--counter <= 0 || !outer_runs) break;
  }
  return c;
}

// Mesa's gallivm counter, measured: the device's counts equal the model's on both sides of
// where it cuts real work (view x (light + 2) - 2 = 65535) and far beyond; the bound in
// raymarch_limits.hpp, 3 passes lower, leaves every loop complete.
TEST(RaymarchLimits, GallivmLoopCounterMatchesItsModel) {
  REQUIRE_VULKAN(ctx);
  if (ctx->device_name().find("llvmpipe") == std::string::npos)
    GTEST_SKIP() << "not Mesa's llvmpipe (" << ctx->device_name() << "): no shared loop counter";
  const auto spirv = vulkan::compile_compute_shader(kNestedLoops, "nested_loops.comp", {});
  struct Case {
    int outer, inner;
  };
  // 256x254, 1x65535: the last real pass is pass 65535; 257x254, 1x65536: one beyond. 512x126
  // and 512x127; the reported 512x128, 2048x128, 4096x4096; 16x8 far inside.
  for (const Case k : {Case{256, 254}, Case{257, 254}, Case{1, 65535}, Case{1, 65536}, Case{512, 126},
                       Case{512, 127}, Case{512, 128}, Case{2048, 128}, Case{4096, 4096}, Case{16, 8}}) {
    const std::int32_t job[4] = {k.outer, k.inner, 0, 0};
    std::vector<vulkan::Buffer> buffers(2);
    buffers[0] = {0, vulkan::BufferKind::uniform, std::vector<std::byte>(sizeof job), false};
    std::memcpy(buffers[0].data.data(), job, sizeof job);
    buffers[1] = {1, vulkan::BufferKind::storage, std::vector<std::byte>(3 * sizeof(std::uint32_t)), true};
    ctx->run(spirv, {}, buffers, 1);
    std::uint32_t done[3];
    std::memcpy(done, buffers[1].data.data(), sizeof done);
    const Counts want = gallivm_model(k.outer, k.inner);
    const std::string name = std::to_string(k.outer) + "x" + std::to_string(k.inner);
    EXPECT_EQ(std::int64_t{done[0]}, want.inner) << name;
    EXPECT_EQ(std::int64_t{done[1]}, want.outer) << name;
    const bool complete = want.inner == std::int64_t{k.outer} * k.inner;
    EXPECT_EQ(complete, std::int64_t{k.outer} * (k.inner + 2) - 2 <= render::kGallivmLoopPassLimit) << name;
    // The guard is conservative: whatever it allows runs in full.
    if (render::raymarch_steps_problem(k.outer, k.inner).empty()) {
      EXPECT_TRUE(complete) << name;
    }
  }
}

TEST(RaymarchLimits, TheBoundAndItsMessage) {
  EXPECT_EQ(render::raymarch_loop_passes(16, 8), 16 * 10 + 1);
  for (const auto& [v, l] : {std::pair{512, 125}, std::pair{256, 253}, std::pair{128, 509}, std::pair{1024, 61},
                            std::pair{16, 8}, std::pair{512, 64}})
    EXPECT_EQ(render::raymarch_steps_problem(v, l), "") << v << "x" << l;
  for (const auto& [v, l] : {std::pair{512, 126}, std::pair{256, 254}, std::pair{512, 127}, std::pair{256, 255},
                            std::pair{512, 128}, std::pair{2048, 128}, std::pair{4096, 4096}}) {
    const std::string why = render::raymarch_steps_problem(v, l);
    EXPECT_TRUE(contains(why, std::to_string(v) + "x" + std::to_string(l))) << why;
    EXPECT_TRUE(contains(why, std::to_string(render::raymarch_loop_passes(v, l)))) << why;
    EXPECT_TRUE(contains(why, "65535")) << why;
    EXPECT_TRUE(contains(why, "LP_MAX_TGSI_LOOP_ITERATIONS")) << why;
  }
}

double radians(double deg) { return deg * std::numbers::pi / 180.0; }

// Rays whose far end the loops would lose first: ground rays from 10 km and a near-horizontal
// sky ray; sun high enough that no step is in the planet's shadow (the shadow edge converges
// as O(1/N), not as the midpoint rule's O(1/N^2)).
std::vector<reference::Geometry> far_end_rays() {
  return {{10000, 100, 30, 0}, {10000, 120, 45, 90}, {2000, 95, 20, 180}, {0, 85, 40, 30}, {5000, 60, 30, 120}};
}

render::SkyQuery query_of(const reference::Geometry& g) {
  const double vz = radians(g.view_zenith_deg), sz = radians(g.sun_zenith_deg), az = radians(g.azimuth_deg);
  const double nu = std::cos(vz) * std::cos(sz) + std::sin(vz) * std::sin(sz) * std::cos(az);
  return {static_cast<float>(g.altitude_m), static_cast<float>(std::cos(vz)), static_cast<float>(std::cos(sz)),
          static_cast<float>(std::clamp(nu, -1.0, 1.0)), render::kWholeRay};
}

// Largest relative error of the radiance over the three channels.
double radiance_error(const render::SkyResult& r, const reference::SkySample& ref) {
  double e = 0;
  for (int c = 0; c < 3; ++c) e = std::max(e, std::abs(r.radiance[c] - ref.radiance[c]) / ref.radiance[c]);
  return e;
}

// At the largest steps the bound allows, the GLSL ray-march converges like the midpoint rule:
// halving both step sizes divides its O(h^2) error by 4 (measured 3.95-4.06 on these rays);
// the test asks for at least 2, plus 3e-5 for float32 rounding (512 summed terms x 2^-24, a
// worst case; measured far below: ratio 4.00 at an error of 1.6e-5). A ray whose loops were cut
// short loses its far end and fails this by far (with the guard lifted, measured: 512x127
// 9.7e-3 against 3.1e-4 at 256x63; 512x128 2.3e-2; 2048x128 0.84).
TEST(RaymarchLimits, RaymarchAtTheBoundConvergesToTheReference) {
  REQUIRE_VULKAN(ctx);
  const atmosphere::Atmosphere atmosphere = atmosphere::preset_atmosphere("earth");
  render::GpuSky sky(*ctx, runtime_cpp::make_engine_tables(atmosphere, std::nullopt, std::nullopt));
  const reference::ReferenceIntegrator ref(atmosphere, reference::ReferenceOptions{1e-7});  // far below the errors compared
  const std::vector<reference::Geometry> rays = far_end_rays();
  std::vector<render::SkyQuery> q;
  for (const reference::Geometry& g : rays) q.push_back(query_of(g));
  struct Pair {
    int view, light;  // at the bound; the coarse run halves both step sizes
  };
  for (const Pair p : {Pair{512, 125}, Pair{256, 253}}) {
    ASSERT_EQ(render::raymarch_steps_problem(p.view, p.light), "");
    const auto fine = sky.evaluate(q, {.method = render::Method::raymarch, .view_steps = p.view, .light_steps = p.light});
    const auto coarse =
        sky.evaluate(q, {.method = render::Method::raymarch, .view_steps = p.view / 2, .light_steps = p.light / 2});
    for (std::size_t i = 0; i < rays.size(); ++i) {
      const reference::SkySample want = ref.evaluate(rays[i]);
      const double e_fine = radiance_error(fine.results[i], want), e_coarse = radiance_error(coarse.results[i], want);
      EXPECT_LE(e_fine, 0.5 * e_coarse + 3e-5)
          << p.view << "x" << p.light << " ray " << i << ": " << e_fine << " vs " << e_coarse;
    }
  }
}

TEST(RaymarchLimits, GpuSkyRefusesStepsBeyondTheBound) {
  REQUIRE_VULKAN(ctx);
  render::GpuSky sky(*ctx, runtime_cpp::make_engine_tables(atmosphere::preset_atmosphere("earth"), std::nullopt, std::nullopt));
  try {
    sky.evaluate({render::SkyQuery{}}, {.method = render::Method::raymarch, .view_steps = 512, .light_steps = 128});
    FAIL() << "512x128 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_TRUE(contains(e.what(), "512x128")) << e.what();
    EXPECT_TRUE(contains(e.what(), "LP_MAX_TGSI_LOOP_ITERATIONS")) << e.what();
  }
}

class RaymarchLimitsCli : public skylut::test::CliTest {};

// The executable refuses the reported settings before any work, naming the limit (exit 2, the
// usage-error code, nothing written).
TEST_F(RaymarchLimitsCli, RenderAndBenchRefuseStepsBeyondTheBound) {
  const std::string out = " --out '" + (dir_ / "sky.png").string() + "'";
  for (const std::string steps : {"512x128", "256x255", "512x127", "2048x128", "4096x4096", "512x126"}) {
    const auto r = run("render -q --preset earth --camera-altitude 0 --sun-zenith 30 --projection perspective "
                       "--width 4 --height 4 --method raymarch --steps " + steps + out);
    EXPECT_EQ(r.exit_code, 2) << steps << "\n" << r.err;
    EXPECT_TRUE(contains(r.err, "--steps " + steps + ": ")) << r.err;
    EXPECT_TRUE(contains(r.err, "LP_MAX_TGSI_LOOP_ITERATIONS")) << r.err;
    EXPECT_TRUE(contains(r.err, "65535")) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir_ / "sky.png")) << steps;
  }
  const auto b = run("bench --list --configs rm-512x128");
  EXPECT_EQ(b.exit_code, 2) << b.err;
  EXPECT_TRUE(contains(b.err, "'rm-512x128' is not offered")) << b.err;
  EXPECT_TRUE(contains(b.err, "LP_MAX_TGSI_LOOP_ITERATIONS")) << b.err;
  // An unknown id within the bound is still just unknown.
  const auto u = run("bench --list --configs rm-512x125");
  EXPECT_EQ(u.exit_code, 2) << u.err;
  EXPECT_TRUE(contains(u.err, "unknown configuration 'rm-512x125'")) << u.err;
}

}  // namespace
