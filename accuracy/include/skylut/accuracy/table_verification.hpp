// A bake's check of its own tables (`skylut bake --verify N`, docs/lut_format.md
// "verification"): a random sample of geometries inside the tables' domain, half from the
// uniform set and half from the twilight focus, sampled as an engine samples them (the CPU
// sampler computes what the GLSL runtime computes) and compared with the double-precision
// reference in the statistics of docs/accuracy.md.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>

#include "skylut/lut_formats/lut_file.hpp"

namespace skylut::runtime_cpp {
class CpuSampler;
}

namespace skylut::accuracy {

// The reference tolerance of a verification: 1e-5 relative is 100x below the tables' median
// error (about 1e-3, docs/accuracy.md), so it moves no reported figure in its third digit,
// at a third of the cost of the 1e-8 that `skylut accuracy` uses.
inline constexpr double kVerificationTolerance = 1e-5;
inline constexpr std::size_t kDefaultVerificationSamples = 2000;
inline constexpr std::uint64_t kDefaultVerificationSeed = 20261218;

// The domain a set of geometries is drawn from for tables a sampler holds: the scattering
// table's altitudes and sun zeniths (a scene profile's ranges), suns capped at 120 deg, or the
// whole atmosphere and suns 0-120 deg without a scattering table.
struct SampledDomain {
  double altitude_min_m = 0.0, altitude_max_m = 0.0;
  double sun_zenith_min_deg = 0.0, sun_zenith_max_deg = 120.0;
};
SampledDomain sampled_domain(const runtime_cpp::CpuSampler& sampler);

struct VerificationOptions {
  std::size_t samples = kDefaultVerificationSamples;  // >= 1
  std::uint64_t seed = kDefaultVerificationSeed;
  double tolerance = kVerificationTolerance;
  unsigned threads = 0;  // reference threads, 0: all cores
  std::function<void(std::size_t, std::size_t)> progress;  // (done, total) reference evaluations
};

// Verifies what `sampler` holds against the reference of its atmosphere, which is single
// scattering: the radiance compared is the tables' Rayleigh + Mie (a multiple component is left
// out). The domain is the
// scattering table's (altitudes, sun zeniths capped at 120 deg), else the whole atmosphere.
// Throws std::invalid_argument for 0 samples.
lut_formats::Verification verify_tables(const runtime_cpp::CpuSampler& sampler,
                                        const VerificationOptions& options = {});

}  // namespace skylut::accuracy
