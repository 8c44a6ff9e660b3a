// The step counts skylut_raymarch_radiance (runtime_glsl/skylut_raymarch.glsl) runs in full on
// Mesa's CPU drivers, lavapipe (Vulkan) and llvmpipe (OpenGL): the devices skylut is tested on.
//
// Mesa's gallivm gives each shader invocation one loop counter shared by all of its loops (the
// functions are inlined): LP_MAX_TGSI_LOOP_ITERATIONS = 65535, gallivm/lp_bld_limits.h. Every
// loop pass ends with counter -= 1 and loops again only while counter > 0 (lp_exec_endloop in
// gallivm/lp_bld_ir_common.c); once it is spent, every loop stops after its current pass,
// silently. The ray-march then integrates the start of the view ray only: too dark, too
// transparent, and fast.
//
// A loop of n iterations runs n + 1 passes (the last one only tests the condition), so the
// ray-march runs at most view x (light + 2) + 1 passes: light + 1 for the light loop and 1 for
// the view loop per view step, and the view loop's last test (a view step in the planet's
// shadow skips its light loop). The limit below counts every pass, the tests too; the device
// cuts real work only from view x (light + 2) - 2 > 65535 on, 3 passes later. Allowed: 512x125,
// 256x253, 128x509, 1024x61; refused: 512x126 and up, 256x254 and up. Measured on the device,
// with the ray-march at the bound: tests/test_raymarch_limits.cpp.
#pragma once

#include <cstdint>
#include <string>

namespace skylut::render {

// Loop passes one shader invocation runs in full on Mesa's gallivm (lavapipe, llvmpipe).
inline constexpr std::int64_t kGallivmLoopPassLimit = 65535;

// The loop passes skylut_raymarch_radiance runs at most for one view ray, condition tests
// included: (light_steps + 1) per view step, plus the view loop's view_steps + 1.
constexpr std::int64_t raymarch_loop_passes(int view_steps, int light_steps) {
  return static_cast<std::int64_t>(view_steps) * (static_cast<std::int64_t>(light_steps) + 2) + 1;
}

// Empty if the ray-march runs these steps in full; else why not, naming the limit.
inline std::string raymarch_steps_problem(int view_steps, int light_steps) {
  const std::string steps = std::to_string(view_steps) + "x" + std::to_string(light_steps);
  if (view_steps < 1 || light_steps < 1) return steps + " ray-march steps: both must be >= 1";
  const std::int64_t passes = raymarch_loop_passes(view_steps, light_steps);
  if (passes <= kGallivmLoopPassLimit) return {};
  return steps + " ray-march steps run view x (light + 2) + 1 = " + std::to_string(passes) +
         " loop passes per view ray, above " + std::to_string(kGallivmLoopPassLimit) +
         ", the loop passes per shader invocation of Mesa's lavapipe/llvmpipe (LP_MAX_TGSI_LOOP_ITERATIONS), "
         "which cut the loops short beyond it (a ray too dark); allowed: view x (light + 2) + 1 <= " +
         std::to_string(kGallivmLoopPassLimit) + ", e.g. 512x125, 256x253, 128x509";
}

}  // namespace skylut::render
