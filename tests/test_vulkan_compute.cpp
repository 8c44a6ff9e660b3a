// vulkan/ (skylut_vulkan): glslang compilation (includes, defines, errors, warnings) and
// compute dispatches with known answers: buffer round trips, uniform buffers, bilinear and
// trilinear sampling of RGBA32F textures against a CPU reference, repetitions and timestamps.
// Tests that need a device skip where ComputeContext::create() finds none.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "skylut/vulkan/vulkan_compute.hpp"

namespace {

using skylut::vulkan::Buffer;
using skylut::vulkan::BufferKind;
using skylut::vulkan::ComputeContext;
using skylut::vulkan::Texture;
using skylut::vulkan::VulkanError;
using skylut::vulkan::VulkanUnavailable;

std::optional<ComputeContext> try_create(std::string& why) {
  try {
    return ComputeContext::create();
  } catch (const VulkanUnavailable& e) {
    why = e.what();
    return std::nullopt;
  }
}

// GTEST_SKIP must run in the test body itself, hence a macro.
#define SKYLUT_REQUIRE_VULKAN(ctx)                                       \
  std::string ctx##_why;                                                 \
  std::optional<ComputeContext> ctx = try_create(ctx##_why);             \
  if (!ctx) GTEST_SKIP() << "no Vulkan device: " << ctx##_why

template <typename T>
std::vector<std::byte> to_bytes(const std::vector<T>& v) {
  std::vector<std::byte> out(v.size() * sizeof(T));
  std::memcpy(out.data(), v.data(), out.size());
  return out;
}

template <typename T>
std::vector<T> from_bytes(const std::vector<std::byte>& b) {
  std::vector<T> out(b.size() / sizeof(T));
  std::memcpy(out.data(), b.data(), out.size() * sizeof(T));
  return out;
}

std::vector<std::uint32_t> compile(const std::string& src, const std::string& name = "test.comp") {
  return skylut::vulkan::compile_compute_shader(src, name, {});
}

Buffer storage(std::uint32_t binding, std::vector<std::byte> data, bool read_back) {
  Buffer b;
  b.binding = binding;
  b.kind = BufferKind::storage;
  b.data = std::move(data);
  b.read_back = read_back;
  return b;
}

// Texel values with many mantissa bits and no symmetry between x, y, z and the channels, so a
// swapped axis, a flipped row order or a wrong channel shows up.
float texel_value(std::uint32_t x, std::uint32_t y, std::uint32_t z, std::uint32_t c) {
  return static_cast<float>(10.0 * std::sin(1.3 * x + 2.1 * y * y + 0.7 * z + 0.37 * c * (x + 1)) +
                            0.01 * (x + 3 * y + 11 * z));
}

Texture make_texture(std::uint32_t binding, std::uint32_t w, std::uint32_t h, std::uint32_t d,
                     bool linear = true) {
  Texture t;
  t.binding = binding;
  t.width = w;
  t.height = h;
  t.depth = d;
  t.is_3d = d > 1;
  t.linear_filter = linear;
  t.rgba.resize(std::size_t{w} * h * d * 4);
  for (std::uint32_t z = 0; z < d; ++z)
    for (std::uint32_t y = 0; y < h; ++y)
      for (std::uint32_t x = 0; x < w; ++x)
        for (std::uint32_t c = 0; c < 4; ++c)
          t.rgba[((std::size_t{z} * h + y) * w + x) * 4 + c] = texel_value(x, y, z, c);
  return t;
}

double texel(const Texture& t, int x, int y, int z, int c) {
  // CLAMP_TO_EDGE
  x = std::clamp(x, 0, static_cast<int>(t.width) - 1);
  y = std::clamp(y, 0, static_cast<int>(t.height) - 1);
  z = std::clamp(z, 0, static_cast<int>(t.depth) - 1);
  return t.rgba[((std::size_t(z) * t.height + y) * t.width + x) * 4 + c];
}

// The Vulkan linear filter in double from the float coordinate the shader saw:
// i = floor(u*size - 0.5), weight = frac(u*size - 0.5), texels clamped to the edge.
double linear_cpu(const Texture& t, std::array<float, 3> uvw, int c) {
  std::array<int, 3> i0{};
  std::array<double, 3> a{};
  const std::array<std::uint32_t, 3> size{t.width, t.height, t.depth};
  const int dims = t.depth > 1 ? 3 : 2;
  for (int k = 0; k < dims; ++k) {
    const double x = double(uvw[k]) * size[k] - 0.5;
    i0[k] = static_cast<int>(std::floor(x));
    a[k] = x - i0[k];
  }
  double sum = 0;
  for (int dz = 0; dz < (dims == 3 ? 2 : 1); ++dz)
    for (int dy = 0; dy < 2; ++dy)
      for (int dx = 0; dx < 2; ++dx) {
        const double w = (dx ? a[0] : 1 - a[0]) * (dy ? a[1] : 1 - a[1]) *
                         (dims == 3 ? (dz ? a[2] : 1 - a[2]) : 1.0);
        sum += w * texel(t, i0[0] + dx, i0[1] + dy, i0[2] + dz, c);
      }
  return sum;
}

// Largest difference between neighbouring texels along `axis` (0 x, 1 y, 2 z).
double max_step(const Texture& t, int axis) {
  double m = 0;
  for (int z = 0; z < int(t.depth); ++z)
    for (int y = 0; y < int(t.height); ++y)
      for (int x = 0; x < int(t.width); ++x)
        for (int c = 0; c < 4; ++c)
          m = std::max(m, std::abs(texel(t, x + (axis == 0), y + (axis == 1), z + (axis == 2), c) -
                                   texel(t, x, y, z, c)));
  return m;
}

// Tolerance of a float32 filter (lavapipe) against the double reference from the same float
// coordinates. The device computes the texel-space position x = u*size - 0.5 in float: two
// roundings, each up to 2^-24 * |u*size| <= 2^-24 * (size + 2) for the points used, and the
// weight frac(x) inherits that error, which moves the result by the weight error times the
// neighbour step along that axis. The blend itself adds a few float roundings of the largest
// texel magnitude (8 half-ulps allowed). For the 5x4 texture (steps <= ~20, |texel| <= ~10.3)
// this is 3.3e-5 (measured on lavapipe: 3.4e-6); 8-bit weights (most real GPUs) would be off
// by up to step/512 ~ 4e-2, so the check does tell an exact filter from a quantised one.
double float_filter_tolerance(const Texture& t) {
  constexpr double eps = std::numeric_limits<float>::epsilon() / 2;  // 2^-24
  double max_abs = 0;
  for (float v : t.rgba) max_abs = std::max(max_abs, std::abs(double(v)));
  const std::array<std::uint32_t, 3> size{t.width, t.height, t.depth};
  double tol = 8 * eps * max_abs;
  for (int axis = 0; axis < (t.depth > 1 ? 3 : 2); ++axis)
    tol += 2 * eps * (size[axis] + 2.0) * max_step(t, axis);
  return tol;
}

// Tolerance where the device is a real GPU: 8-bit fixed-point weights (1/256 steps) per axis.
double gpu_filter_tolerance(const Texture& t) {
  double lo = 0, hi = 0;
  for (float v : t.rgba) lo = std::min(lo, double(v)), hi = std::max(hi, double(v));
  const int axes = t.depth > 1 ? 3 : 2;
  return axes * (hi - lo) / 512.0 + 1e-5 * std::max(std::abs(lo), std::abs(hi));
}

// ---- compilation (no device needed) ---------------------------------------------------------

constexpr const char* kTrivial = R"(#version 450
layout(local_size_x = 1) in;
layout(std430, binding = 0) buffer Data { float v[]; };
void main() { v[0] = 1.0; }
)";

TEST(VulkanCompile, ProducesSpirv) {
  const auto spirv = compile(kTrivial);
  ASSERT_GT(spirv.size(), 5u);
  EXPECT_EQ(spirv[0], 0x07230203u);           // SPIR-V magic
  EXPECT_EQ(spirv[1], (1u << 16) | (3u << 8));  // SPIR-V 1.3 (Vulkan 1.1)
}

TEST(VulkanCompile, SyntaxErrorCarriesTheInfoLog) {
  try {
    compile("#version 450\nlayout(local_size_x = 1) in;\nvoid main() { float x = ; }\n", "broken.comp");
    FAIL() << "compiled a syntax error";
  } catch (const VulkanError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("broken.comp"), std::string::npos) << m;
    EXPECT_NE(m.find("ERROR: broken.comp:3"), std::string::npos) << m;  // file:line of the log
    EXPECT_NE(m.find("syntax error"), std::string::npos) << m;
  }
}

class TempDir {
 public:
  TempDir() {
    path_ = std::filesystem::temp_directory_path() /
            ("skylut_vulkan_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
             "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  const std::filesystem::path& path() const { return path_; }
  void write(const std::string& relative, const std::string& text) const {
    const auto p = path_ / relative;
    std::filesystem::create_directories(p.parent_path());
    std::ofstream(p) << text;
  }

 private:
  std::filesystem::path path_;
};

// sub/outer.glsl is found through the include directory; inner.glsl only next to it.
void write_include_tree(const TempDir& dir) {
  dir.write("inc/sub/outer.glsl",
            "#ifndef OUTER_GLSL\n#define OUTER_GLSL\n#include \"inner.glsl\"\n"
            "float outer_value(float x) { return inner_scale() * x; }\n#endif\n");
  dir.write("inc/sub/inner.glsl",
            "#ifndef INNER_GLSL\n#define INNER_GLSL\nfloat inner_scale() { return SCALE; }\n#endif\n");
}

constexpr const char* kIncluding = R"(#version 450
#include "sub/outer.glsl"
#include <sub/outer.glsl>
layout(local_size_x = 1) in;
layout(std430, binding = 0) buffer Data { float v[]; };
void main() { v[0] = outer_value(v[0]) + float(OFFSET); }
)";

TEST(VulkanCompile, IncludesResolveThroughDirectoriesAndTheIncluder) {
  TempDir dir;
  write_include_tree(dir);
  const auto spirv = skylut::vulkan::compile_compute_shader(kIncluding, "including.comp",
                                                         {dir.path() / "nowhere", dir.path() / "inc"},
                                                         {"SCALE 3.0", "OFFSET=4"});
  EXPECT_EQ(spirv[0], 0x07230203u);
}

TEST(VulkanCompile, MissingIncludeNamesTheFile) {
  TempDir dir;
  try {
    skylut::vulkan::compile_compute_shader("#version 450\n#include \"missing_file.glsl\"\n"
                                       "layout(local_size_x = 1) in;\nvoid main() {}\n",
                                       "needs_missing.comp", {dir.path()});
    FAIL() << "compiled with a missing include";
  } catch (const VulkanError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("needs_missing.comp"), std::string::npos) << m;
    EXPECT_NE(m.find("missing_file.glsl"), std::string::npos) << m;
    EXPECT_NE(m.find(dir.path().string()), std::string::npos) << m;  // where it looked
  }
}

TEST(VulkanCompile, UndefinedMacroWithoutItsDefineFails) {
  TempDir dir;
  write_include_tree(dir);
  // No SCALE/OFFSET: proves the defines above really reached the shader.
  EXPECT_THROW(skylut::vulkan::compile_compute_shader(kIncluding, "including.comp", {dir.path() / "inc"}),
               VulkanError);
}

TEST(VulkanCompile, WarningsAreErrorsOnlyWhenAsked) {
  // glslang 12 warns "extension not supported" for an unknown extension with `enable`.
  const std::string src =
      "#version 450\n#extension GL_EXT_skylut_no_such_extension : enable\n"
      "layout(local_size_x = 1) in;\nvoid main() {}\n";
  try {
    skylut::vulkan::compile_compute_shader(src, "warns.comp", {}, {}, true);
    FAIL() << "a warning passed with warnings_as_errors";
  } catch (const VulkanError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("WARNING: warns.comp:2"), std::string::npos) << m;
    EXPECT_NE(m.find("GL_EXT_skylut_no_such_extension"), std::string::npos) << m;
  }
  EXPECT_NO_THROW(skylut::vulkan::compile_compute_shader(src, "warns.comp", {}, {}, false));
}

TEST(VulkanCompile, MultiLineDefineIsRejected) {
  EXPECT_THROW(skylut::vulkan::compile_compute_shader(kTrivial, "t.comp", {}, {"A 1\n#define B 2"}),
               VulkanError);
}

// ---- dispatches ---------------------------------------------------------------------------

TEST(VulkanRun, ReportsTheDevice) {
  SKYLUT_REQUIRE_VULKAN(ctx);
  EXPECT_FALSE(ctx->device_name().empty());
  EXPECT_NE(ctx->driver_info().find(ctx->device_name()), std::string::npos);
  std::cout << "Vulkan device: " << ctx->driver_info() << "\n";
}

TEST(VulkanRun, StorageBufferRoundTrip) {
  SKYLUT_REQUIRE_VULKAN(ctx);
  // 1000 values over work groups of 64: the last group is partial, the bound check matters.
  const auto spirv = compile(R"(#version 450
layout(local_size_x = 64) in;
layout(std430, binding = 0) buffer Data { float v[]; };
layout(std430, binding = 1) buffer Untouched { float u[]; };
void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i < v.length()) v[i] *= 2.0;
  if (i < u.length()) u[i] = -1.0;  // written on the device, not read back
}
)");
  std::vector<float> values(1000), other(16, 7.0f);
  for (std::size_t i = 0; i < values.size(); ++i) values[i] = 0.37f * float(i) - 100.0f;
  std::vector<Buffer> buffers{storage(0, to_bytes(values), true), storage(1, to_bytes(other), false)};
  ctx->run(spirv, {}, buffers, (1000 + 63) / 64);
  const auto out = from_bytes<float>(buffers[0].data);
  ASSERT_EQ(out.size(), values.size());
  for (std::size_t i = 0; i < values.size(); ++i) ASSERT_EQ(out[i], 2.0f * values[i]) << i;  // exact
  EXPECT_EQ(from_bytes<float>(buffers[1].data), other);  // read_back = false keeps the host copy
}

TEST(VulkanRun, UniformBufferStd140IsRead) {
  SKYLUT_REQUIRE_VULKAN(ctx);
  const auto spirv = compile(R"(#version 450
layout(local_size_x = 4) in;
layout(std140, binding = 0) uniform Params { vec4 offset; vec4 scale[4]; float bias; };
layout(std430, binding = 1) writeonly buffer Out { vec4 result[]; };
void main() {
  uint i = gl_GlobalInvocationID.x;
  result[i] = offset + scale[i] * float(i) + vec4(bias);
}
)");
  // std140: vec4 offset (16 bytes), vec4 scale[4] (stride 16), float bias at byte 80.
  std::vector<float> params(24, 0.0f);
  for (int c = 0; c < 4; ++c) params[c] = 0.5f + float(c);
  for (int i = 0; i < 4; ++i)
    for (int c = 0; c < 4; ++c) params[4 + 4 * i + c] = float(10 * i + c);
  params[20] = 0.25f;
  Buffer uniform;
  uniform.binding = 0;
  uniform.kind = BufferKind::uniform;
  uniform.data = to_bytes(params);
  std::vector<Buffer> buffers{uniform, storage(1, to_bytes(std::vector<float>(16, 0.0f)), true)};
  ctx->run(spirv, {}, buffers, 1);
  const auto out = from_bytes<float>(buffers[1].data);
  for (int i = 0; i < 4; ++i)
    for (int c = 0; c < 4; ++c)
      EXPECT_EQ(out[4 * i + c], params[c] + params[4 + 4 * i + c] * float(i) + 0.25f) << i << "," << c;
}

TEST(VulkanRun, IncludedCodeAndDefinesRun) {
  SKYLUT_REQUIRE_VULKAN(ctx);
  TempDir dir;
  write_include_tree(dir);
  const auto spirv = skylut::vulkan::compile_compute_shader(kIncluding, "including.comp", {dir.path() / "inc"},
                                                         {"SCALE 3.0", "OFFSET=4"});
  std::vector<Buffer> buffers{storage(0, to_bytes(std::vector<float>{2.5f}), true)};
  ctx->run(spirv, {}, buffers, 1);
  EXPECT_EQ(from_bytes<float>(buffers[0].data)[0], 3.0f * 2.5f + 4.0f);
}

// Texture coordinates: exact texel centres, weights that are not multiples of 1/256, and
// points outside [0, 1] (clamp to edge).
std::vector<std::array<float, 3>> sample_points(const Texture& t) {
  const std::array<double, 3> size{double(t.width), double(t.height), double(t.depth)};
  const std::vector<std::array<double, 3>> texel_space{
      {0.5, 0.5, 0.5},    {1.5, 2.5, 1.5},     {1.8, 0.5 + 0.3, 2.123}, {2.71, 1.123, 0.9},
      {0.1, 3.95, 4.4},   {4.9, 0.05, 2.5},    {3.333, 2.777, 3.001},  {-0.7, 1.6, -1.0},
      {5.6, 5.2, 6.3},    {2.02, 1.98, 2.03},    {0.25, 3.6, 1.77},      {4.49, 1.51, 0.51}};
  std::vector<std::array<float, 3>> out;
  for (const auto& p : texel_space)
    out.push_back({float(p[0] / size[0]), float(p[1] / size[1]), float(p[2] / size[2])});
  return out;
}

TEST(VulkanRun, BilinearSamplingMatchesTheCpuFilter) {
  SKYLUT_REQUIRE_VULKAN(ctx);
  const auto spirv = compile(R"(#version 450
layout(local_size_x = 8) in;
layout(binding = 0) uniform sampler2D linear_tex;
layout(binding = 1) uniform sampler2D nearest_tex;
layout(std430, binding = 2) readonly buffer Coords { vec4 coord[]; };  // xy: uv, zw: texel
layout(std430, binding = 3) writeonly buffer Out { vec4 result[]; };
void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i >= coord.length()) return;
  result[4 * i + 0] = textureLod(linear_tex, coord[i].xy, 0.0);
  result[4 * i + 1] = texture(linear_tex, coord[i].xy);  // implicit LOD in compute: level 0
  result[4 * i + 2] = textureLod(nearest_tex, coord[i].xy, 0.0);
  result[4 * i + 3] = texelFetch(linear_tex, ivec2(coord[i].zw), 0);
}
)");
  const Texture tex = make_texture(0, 5, 4, 1);  // 5 wide, 4 high: transposition shows
  const Texture nearest = make_texture(1, 5, 4, 1, false);
  const auto points = sample_points(tex);
  std::vector<float> coords;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const float fx = float(i % 5), fy = float((i * 3) % 4);
    coords.insert(coords.end(), {points[i][0], points[i][1], fx, fy});
  }
  const std::size_t n = points.size();
  std::vector<Buffer> buffers{storage(2, to_bytes(coords), false),
                              storage(3, to_bytes(std::vector<float>(n * 16, 0.0f)), true)};
  ctx->run(spirv, {tex, nearest}, buffers, static_cast<std::uint32_t>((n + 7) / 8));
  const auto out = from_bytes<float>(buffers[1].data);

  const double tol = ctx->is_cpu_device() ? float_filter_tolerance(tex) : gpu_filter_tolerance(tex);
  double max_err = 0;
  for (std::size_t i = 0; i < n; ++i) {
    for (int c = 0; c < 4; ++c) {
      const double want = linear_cpu(tex, points[i], c);
      const double err = std::abs(out[16 * i + c] - want);
      max_err = std::max(max_err, err);
      EXPECT_LE(err, tol) << "sample " << i << " channel " << c;
      EXPECT_EQ(out[16 * i + 4 + c], out[16 * i + c]) << "texture() differs from textureLod(0)";
      // Nearest: the texel containing the coordinate (none of the points is on a texel edge).
      const int nx = static_cast<int>(std::floor(double(points[i][0]) * 5));
      const int ny = static_cast<int>(std::floor(double(points[i][1]) * 4));
      EXPECT_EQ(out[16 * i + 8 + c], float(texel(nearest, nx, ny, 0, c))) << "nearest, sample " << i;
      EXPECT_EQ(out[16 * i + 12 + c], float(texel(tex, int(i % 5), int((i * 3) % 4), 0, c)))
          << "texelFetch, sample " << i;
    }
  }
  std::cout << "bilinear max |error| " << max_err << " (tolerance " << tol << ")\n";
  RecordProperty("bilinear_max_abs_error", std::to_string(max_err));
}

TEST(VulkanRun, TrilinearSamplingMatchesTheCpuFilter) {
  SKYLUT_REQUIRE_VULKAN(ctx);
  const auto spirv = compile(R"(#version 450
layout(local_size_x = 8) in;
layout(binding = 0) uniform sampler3D volume;
layout(std430, binding = 1) readonly buffer Coords { vec4 coord[]; };  // xyz: uvw, w: unused
layout(std430, binding = 2) writeonly buffer Out { vec4 result[]; };
void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i >= coord.length()) return;
  result[2 * i + 0] = textureLod(volume, coord[i].xyz, 0.0);
  result[2 * i + 1] = texelFetch(volume, ivec3(i % 4u, i % 3u, i % 5u), 0);
}
)");
  const Texture tex = make_texture(0, 4, 3, 5);  // every axis a different size
  const auto points = sample_points(tex);
  std::vector<float> coords;
  for (const auto& p : points) coords.insert(coords.end(), {p[0], p[1], p[2], 0.0f});
  const std::size_t n = points.size();
  std::vector<Buffer> buffers{storage(1, to_bytes(coords), false),
                              storage(2, to_bytes(std::vector<float>(n * 8, 0.0f)), true)};
  ctx->run(spirv, {tex}, buffers, static_cast<std::uint32_t>((n + 7) / 8));
  const auto out = from_bytes<float>(buffers[1].data);

  const double tol = ctx->is_cpu_device() ? float_filter_tolerance(tex) : gpu_filter_tolerance(tex);
  double max_err = 0;
  for (std::size_t i = 0; i < n; ++i) {
    for (int c = 0; c < 4; ++c) {
      const double err = std::abs(out[8 * i + c] - linear_cpu(tex, points[i], c));
      max_err = std::max(max_err, err);
      EXPECT_LE(err, tol) << "sample " << i << " channel " << c;
      EXPECT_EQ(out[8 * i + 4 + c], float(texel(tex, int(i % 4), int(i % 3), int(i % 5), c)))
          << "texelFetch, sample " << i;
    }
  }
  std::cout << "trilinear max |error| " << max_err << " (tolerance " << tol << ")\n";
  RecordProperty("trilinear_max_abs_error", std::to_string(max_err));
}

TEST(VulkanRun, RepetitionsAreTimedAndOrdered) {
  SKYLUT_REQUIRE_VULKAN(ctx);
  // Each repetition adds 1: the final 5 shows all five ran, in order, with the barrier
  // between them (each reads what the previous one wrote).
  const auto spirv = compile(R"(#version 450
layout(local_size_x = 64) in;
layout(std430, binding = 0) buffer Data { float v[]; };
void main() { uint i = gl_GlobalInvocationID.x; if (i < v.length()) v[i] += 1.0; }
)");
  std::vector<Buffer> buffers{storage(0, to_bytes(std::vector<float>(4096, 0.0f)), true)};
  const auto r = ctx->run(spirv, {}, buffers, 4096 / 64, 1, 1, 5);
  for (float v : from_bytes<float>(buffers[0].data)) ASSERT_EQ(v, 5.0f);
  EXPECT_GT(r.wall_ms, 0.0);
  if (!ctx->has_timestamps()) {
    EXPECT_TRUE(r.gpu_ms.empty());
    GTEST_SKIP() << "the compute queue has no timestamps";
  }
  ASSERT_EQ(r.gpu_ms.size(), 5u);
  for (double ms : r.gpu_ms) EXPECT_GE(ms, 0.0);
  auto sorted = r.gpu_ms;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(r.gpu_ms_median, sorted[2]);
  EXPECT_LE(r.gpu_ms_median * 5, r.wall_ms * 1.01 + 1.0);  // dispatch time within wall time
  std::cout << "gpu ms:";
  for (double ms : r.gpu_ms) std::cout << " " << ms;
  std::cout << "; wall " << r.wall_ms << " ms\n";
}

TEST(VulkanRun, BadArgumentsThrowVulkanError) {
  SKYLUT_REQUIRE_VULKAN(ctx);
  const auto spirv = compile(kTrivial);
  std::vector<Buffer> twice{storage(0, to_bytes(std::vector<float>(4, 0.0f)), false),
                            storage(0, to_bytes(std::vector<float>(4, 0.0f)), false)};
  EXPECT_THROW(ctx->run(spirv, {}, twice, 1), VulkanError);
  std::vector<Buffer> one{storage(0, to_bytes(std::vector<float>(4, 0.0f)), false)};
  EXPECT_THROW(ctx->run({1, 2, 3}, {}, one, 1), VulkanError);          // not SPIR-V
  EXPECT_THROW(ctx->run(spirv, {}, one, 0), VulkanError);              // no work groups
  EXPECT_THROW(ctx->run(spirv, {}, one, 1, 1, 1, 0), VulkanError);     // no repetitions
  Texture bad = make_texture(1, 3, 3, 1);
  bad.rgba.pop_back();
  EXPECT_THROW(ctx->run(spirv, {bad}, one, 1), VulkanError);           // rgba size mismatch
  // The context still works after the rejected runs.
  ctx->run(spirv, {}, one, 1);
}

}  // namespace
