// The sun disc does not depend on the GPU's cos/sin: skylut_sun_disc_radiance_through, run on
// Vulkan with cos and sin replaced by versions off by 2^-11 (the absolute error GLSL ES 3.00
// allows for cos on [-pi, pi]), draws the same disc, bit for bit, as with the exact functions.
// The same emulation applied to the disc test written with the shader's cos (nu < cos(a)) shows
// the emulation bites: that disc is several times wider. Skips where no Vulkan device exists.
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "skylut/atmosphere/atmosphere.hpp"
#include "skylut/runtime_cpp/engine_tables.hpp"
#include "skylut/vulkan/vulkan_compute.hpp"

namespace {
using namespace skylut;

// Replaces cos and sin in everything compiled after it, the runtime included.
constexpr const char* kCoarseTrig = R"(
float skylut_test_coarse_cos(float x) { return cos(x) - 1.0 / 2048.0; }
float skylut_test_coarse_sin(float x) { return sin(x) + 1.0 / 2048.0; }
#define cos(x) skylut_test_coarse_cos(x)
#define sin(x) skylut_test_coarse_sin(x)
)";

constexpr const char* kDiscShader = R"(
layout(local_size_x = 64) in;
layout(std140, binding = 0) uniform SkylutBlock { SkylutParams skylut_params; };
layout(std140, binding = 4) uniform Job { ivec4 job; };
layout(std430, binding = 5) readonly buffer Nus { float nus[]; };
layout(std430, binding = 6) writeonly buffer Results { vec4 results[]; };
// The disc as a shader would draw it from the angle alone (the test's control).
vec3 disc_from_angle(float nu)
{
    float a = skylut_params.sun_angular_radius_rad;
    if (nu < cos(a)) return vec3(0.0);
    float s = sin(0.5 * a);
    return skylut_params.solar_irradiance / (4.0 * SKYLUT_PI * s * s);
}
void main()
{
    uint i = gl_GlobalInvocationID.x;
    if (i >= uint(job.x)) return;
    float nu = nus[i];
    vec3 l = job.y == 0 ? skylut_sun_disc_radiance_through(skylut_params, nu, vec3(1.0)) : disc_from_angle(nu);
    results[i] = vec4(l, cos(skylut_params.sun_angular_radius_rad));
}
)";

std::string read_file(const char* path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Disc {
  std::vector<float> radiance;  // red channel per probe
  float shader_cos = 0;         // the shader's cos(sun_angular_radius_rad)
};

// Probes at angles theta_k = k * step from the sun's centre, nu = cos(theta) rounded to float
// (what a float dot product of unit vectors gives).
constexpr int kProbes = 4096;
constexpr double kStepRad = 2.0 * runtime_cpp::kSunAngularRadiusRad / 256.0;  // 1/128 of the radius

std::vector<float> probe_cosines() {
  std::vector<float> nus(kProbes);
  for (int k = 0; k < kProbes; ++k) nus[k] = static_cast<float>(std::cos(k * kStepRad));
  return nus;
}

Disc run_disc(vulkan::ComputeContext& context, const runtime_cpp::SkylutParamsBlock& params, bool coarse,
              bool from_angle) {
  const std::string source = std::string("#version 450\n") + (coarse ? kCoarseTrig : "") +
                             read_file(SKYLUT_TEST_GLSL450) + "\n" + kDiscShader;
  const auto spirv = vulkan::compile_compute_shader(source, "sun_disc_precision.comp", {});
  const std::vector<float> nus = probe_cosines();
  const std::int32_t job[4] = {kProbes, from_angle ? 1 : 0, 0, 0};
  std::vector<vulkan::Buffer> buffers(4);
  auto bytes = [](const void* p, std::size_t n) {
    std::vector<std::byte> out(n);
    std::memcpy(out.data(), p, n);
    return out;
  };
  buffers[0] = {0, vulkan::BufferKind::uniform, bytes(&params, sizeof params), false};
  buffers[1] = {4, vulkan::BufferKind::uniform, bytes(job, sizeof job), false};
  buffers[2] = {5, vulkan::BufferKind::storage, bytes(nus.data(), nus.size() * 4), false};
  buffers[3] = {6, vulkan::BufferKind::storage, std::vector<std::byte>(kProbes * 16), true};
  context.run(spirv, {}, buffers, (kProbes + 63) / 64);
  const auto* out = reinterpret_cast<const float*>(buffers[3].data.data());
  Disc d;
  for (int k = 0; k < kProbes; ++k) d.radiance.push_back(out[k * 4]);
  d.shader_cos = out[3];
  return d;
}

// Angular radius of the drawn disc: the largest probe angle with light, rad.
double drawn_radius_rad(const Disc& d) {
  double r = -1;
  for (int k = 0; k < kProbes; ++k)
    if (d.radiance[k] > 0) r = k * kStepRad;
  return r;
}

TEST(SunDiscPrecision, CoarseCosLeavesTheDiscUnchanged) {
  std::optional<vulkan::ComputeContext> context;
  try {
    context.emplace(vulkan::ComputeContext::create());
  } catch (const vulkan::VulkanUnavailable& e) {
    GTEST_SKIP() << "no Vulkan device: " << e.what();
  }
  const atmosphere::Atmosphere earth = atmosphere::preset_atmosphere("earth");
  const runtime_cpp::SkylutParamsBlock params = runtime_cpp::make_params_block(earth, nullptr, nullptr);
  const double a = runtime_cpp::kSunAngularRadiusRad;

  const Disc exact = run_disc(*context, params, false, false);
  const Disc coarse = run_disc(*context, params, true, false);
  // The emulation is in force: the shader's cos is off by 2^-11 (exactly, up to float rounding
  // of the subtraction, 1 ulp = 6e-8 near 1).
  EXPECT_NEAR(double(exact.shader_cos) - double(coarse.shader_cos), 1.0 / 2048.0, 1.2e-7);

  // Same disc, bit for bit: the runtime calls neither cos nor sin for it.
  ASSERT_EQ(exact.radiance.size(), coarse.radiance.size());
  for (int k = 0; k < kProbes; ++k) ASSERT_EQ(exact.radiance[k], coarse.radiance[k]) << "probe " << k;

  // Every probe is inside exactly when its float cosine is >= the block's float cos(a) (a
  // float comparison on the GPU is exact), and the radiance is E times the block's 1/sr.
  const std::vector<float> nus = probe_cosines();
  for (int k = 0; k < kProbes; ++k) {
    const bool inside = nus[k] >= params.sun_cos_angular_radius;
    const float want = inside ? params.solar_irradiance[0] * params.sun_disc_inverse_solid_angle_per_sr : 0.0f;
    ASSERT_EQ(coarse.radiance[k], want) << "probe " << k << " at " << k * kStepRad << " rad";
  }
  // The drawn radius is the Sun's to within the float rounding of the cosines: an error of
  // 2^-24 (half an ulp below 1) in cos moves the edge by 2^-24 / sin(a) = 1.3e-5 rad, 0.28 %
  // of a, plus one probe step (1/128 of a, 0.78 %).
  EXPECT_NEAR(drawn_radius_rad(coarse), a, a * (0.0028 + 1.0 / 128.0));

  // The control: the disc drawn with the shader's own cos and sin is wider with the coarse
  // functions (acos(cos a - 2^-11) = 6.8 a), so the test above would have seen a runtime that
  // used them.
  const Disc control_exact = run_disc(*context, params, false, true);
  const Disc control_coarse = run_disc(*context, params, true, true);
  EXPECT_NEAR(drawn_radius_rad(control_exact), a, a * (0.0028 + 1.0 / 128.0));
  EXPECT_GT(drawn_radius_rad(control_coarse), 5.0 * a);
}

TEST(SunDiscPrecision, BlockCarriesTheDiscInDouble) {
  const atmosphere::Atmosphere earth = atmosphere::preset_atmosphere("earth");
  for (double a : {runtime_cpp::kSunAngularRadiusRad, 1e-3, 0.05}) {
    const runtime_cpp::SkylutParamsBlock p = runtime_cpp::make_params_block(earth, nullptr, nullptr, a);
    EXPECT_EQ(p.sun_cos_angular_radius, static_cast<float>(std::cos(a)));
    // 1 / (2 pi (1 - cos a)), with 1 - cos a from the series a^2/2 - a^4/24 + a^6/720 (its
    // next term, a^8/40320, is below 1e-13 relative for a <= 0.05): an independent form.
    const double one_minus_cos = a * a / 2 - std::pow(a, 4) / 24 + std::pow(a, 6) / 720;
    const double want = 1.0 / (2.0 * 3.14159265358979323846 * one_minus_cos);
    // Float rounding of the block's value: half an ulp, 6e-8 relative.
    EXPECT_NEAR(p.sun_disc_inverse_solid_angle_per_sr, want, want * 6e-8) << "a = " << a;
  }
}

}  // namespace
