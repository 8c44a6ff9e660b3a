#include "verify_baked.hpp"

#include "skylut/accuracy/table_verification.hpp"
#include "skylut/runtime_cpp/cpu_sampler.hpp"

namespace skylut::generator::detail {

lut_formats::Verification verify_baked_tables(const atmosphere::Atmosphere& atmosphere,
                                              std::optional<lut_formats::Table> transmittance,
                                              std::optional<lut_formats::Table> scattering,
                                              const DirectoryBakeOptions& directory, const BakeProgress& progress) {
  if (transmittance) lut_formats::round_to_stored_precision(*transmittance);
  // The reference the verification runs is single scattering: accuracy::verify_tables compares
  // the single-scattering components of a table with the multiple component (the multiple
  // scattering against the full sky: skylut bench --multiple-scattering).
  if (scattering) lut_formats::round_to_stored_precision(*scattering);
  const runtime_cpp::CpuSampler sampler(atmosphere, std::move(transmittance), std::move(scattering));
  accuracy::VerificationOptions verify;
  verify.samples = directory.verify_samples;
  verify.seed = directory.verify_seed;
  if (progress)
    verify.progress = [&progress](std::size_t done, std::size_t total) {
      progress("verification", total ? static_cast<double>(done) / static_cast<double>(total) : 1.0);
    };
  return accuracy::verify_tables(sampler, verify);
}

double judged_p99(const lut_formats::Verification& v) {
  return v.radiance ? v.radiance->p99 : v.transmittance ? v.transmittance->p99 : 0.0;
}

}  // namespace skylut::generator::detail
