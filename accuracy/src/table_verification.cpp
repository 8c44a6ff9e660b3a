#include "skylut/accuracy/table_verification.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <vector>

#include "skylut/accuracy/splits.hpp"
#include "skylut/reference/geometry_set.hpp"
#include "skylut/reference/reference.hpp"
#include "skylut/runtime_cpp/cpu_sampler.hpp"

namespace skylut::accuracy {
namespace {

lut_formats::VerifiedError summary(const ErrorStatistics& s) {
  return {s.count, s.median, s.p99, s.max};
}

}  // namespace

SampledDomain sampled_domain(const runtime_cpp::CpuSampler& sampler) {
  SampledDomain d;
  d.altitude_max_m = sampler.atmosphere().thickness_m();
  if (const lut_formats::TableMetadata* m = sampler.scattering_metadata()) {
    d.altitude_min_m = m->altitude_min_m;
    d.altitude_max_m = m->altitude_top_m();
    d.sun_zenith_max_deg = std::min(m->sun_zenith_max_deg, 120.0);
    d.sun_zenith_min_deg = std::min(m->sun_zenith_min_deg, d.sun_zenith_max_deg);
  }
  return d;
}

lut_formats::Verification verify_tables(const runtime_cpp::CpuSampler& sampler,
                                        const VerificationOptions& options) {
  if (options.samples == 0) throw std::invalid_argument("verification samples: 0; expected >= 1");
  const auto start = std::chrono::steady_clock::now();
  const atmosphere::Atmosphere& atm = sampler.atmosphere();
  const SampledDomain dom = sampled_domain(sampler);
  const double h0 = dom.altitude_min_m, h1 = dom.altitude_max_m, s0 = dom.sun_zenith_min_deg,
               s1 = dom.sun_zenith_max_deg;
  // Half from each set, drawn with seeds derived from one: the uniform set shows the daylight
  // error, the twilight one the golden and blue hours where tables are weakest.
  const std::size_t twilight_count = options.samples / 2;
  std::vector<reference::Geometry> set = reference::focus_geometry_set(
      reference::GeometryFocus::uniform, atm.bottom_radius_m, h0, h1, s0, s1,
      options.samples - twilight_count, options.seed);
  const std::vector<reference::Geometry> twilight = reference::focus_geometry_set(
      reference::GeometryFocus::twilight, atm.bottom_radius_m, h0, h1, s0, s1, twilight_count,
      options.seed + 1);
  set.insert(set.end(), twilight.begin(), twilight.end());

  const reference::ReferenceIntegrator ref(atm, reference::ReferenceOptions{options.tolerance});
  const std::vector<reference::SkySample> refs =
      reference::evaluate_batch(ref, set, options.threads, options.progress);
  const reference::SkySample noon = ref.evaluate(reference::Geometry{0.0, 0.0, 0.0, 0.0});

  // Radiance against the components the table holds (a profile may leave one out).
  const lut_formats::TableMetadata* sm = sampler.scattering_metadata();
  const bool with_rayleigh = !sm || sm->rayleigh;
  const bool with_mie = !sm || sm->mie;
  SkyErrorSplits sky(noon.radiance);
  for (std::size_t i = 0; i < set.size(); ++i) {
    const reference::Geometry& g = set[i];
    const reference::SkySample& r = refs[i];
    const runtime_cpp::SampledSky s =
        sampler.sample(g.altitude_m, g.view_zenith_deg, g.sun_zenith_deg, g.azimuth_deg);
    if (sampler.has_transmittance()) sky.add_transmittance(g, i, s.transmittance, r.transmittance);
    if (sampler.has_scattering()) {
      atmosphere::Rgb want{};
      atmosphere::Rgb single{};  // the reference is single scattering: a multiple component is left out
      for (int ch = 0; ch < 3; ++ch) {
        want[ch] = (with_rayleigh ? r.rayleigh[ch] : 0.0) + (with_mie ? r.mie[ch] : 0.0);
        single[ch] = s.rayleigh[ch] + s.mie[ch];
      }
      sky.add_radiance(g, i, single, want);
    }
  }

  lut_formats::Verification v;
  v.samples = set.size();
  v.seed = options.seed;
  v.twilight_samples = twilight_count;
  v.reference_tolerance = options.tolerance;
  ErrorStatistics worst;
  if (sampler.has_transmittance()) {
    worst = sky.transmittance().statistics();
    v.transmittance = summary(worst);
    v.worst_quantity = "transmittance";
  }
  if (sampler.has_scattering()) {
    worst = sky.all_suns().statistics();
    v.radiance = summary(worst);
    v.radiance_sun_up = summary(sky.sun_up().statistics());
    v.worst_quantity = "radiance";
  }
  v.worst_error = worst.max;
  v.worst_altitude_m = worst.max_at.altitude_m;
  v.worst_view_zenith_deg = worst.max_at.view_zenith_deg;
  v.worst_sun_zenith_deg = worst.max_at.sun_zenith_deg;
  v.worst_azimuth_deg = worst.max_at.azimuth_deg;
  v.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return v;
}

}  // namespace skylut::accuracy
