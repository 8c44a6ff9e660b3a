// The reference's sky irradiance (sky_irradiance.hpp): the samplers' quadrature nodes, each a
// reference evaluation, refined by doubling both node counts until the result settles.
#include "skylut/reference/sky_irradiance.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <exception>
#include <system_error>
#include <thread>
#include <vector>

#include "skylut_math/hemisphere_nodes.hpp"
#include "skylut_math/shared_math.hpp"

namespace skylut::reference {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

atmosphere::Rgb direct_sun(const ReferenceIntegrator& integrator, double altitude_m, double sun_zenith_deg,
                           double facing) {
  atmosphere::Rgb out{};
  if (facing <= 0.0) return out;
  const SkySample sun = integrator.evaluate(Geometry{altitude_m, sun_zenith_deg, sun_zenith_deg, 0.0});
  if (sun.hits_ground) return out;
  for (int c = 0; c < 3; ++c) out[c] = integrator.atmosphere().solar_irradiance[c] * sun.transmittance[c] * facing;
  return out;
}

}  // namespace

atmosphere::Rgb sky_irradiance_at_rule(const ReferenceIntegrator& integrator, const SurfaceGeometry& surface,
                                       int zenith_nodes, int azimuth_nodes, unsigned threads) {
  const atmosphere::Atmosphere& a = integrator.atmosphere();
  const double R = a.bottom_radius_m;
  const double r = R + std::max(surface.altitude_m, 0.0);
  const auto nodes = shared_math::irradiance_nodes(surface.normal_zenith_deg, surface.normal_azimuth_deg, zenith_nodes, azimuth_nodes,
                                                   shared_math::f64::skylut_horizon_mu(R, r - R));
  std::vector<Geometry> rays;
  rays.reserve(nodes.size());
  for (const auto& node : nodes)
    rays.push_back(Geometry{surface.altitude_m, node.view_zenith_deg, surface.sun_zenith_deg, node.azimuth_deg});
  const std::vector<SkySample> samples = evaluate_batch(integrator, rays, threads);
  const bool ground_reflects = a.ground_albedo != atmosphere::Rgb{0, 0, 0};
  const double mu_s = std::cos(surface.sun_zenith_deg * kDeg);
  atmosphere::Rgb e{};
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    atmosphere::Rgb l = samples[i].radiance;
    if (samples[i].hits_ground && ground_reflects) {
      const double mu = std::cos(nodes[i].view_zenith_deg * kDeg);
      const double nu = shared_math::cosine_between_deg(nodes[i].view_zenith_deg, nodes[i].azimuth_deg, surface.sun_zenith_deg, 0.0);
      const double d = shared_math::f64::skylut_distance_to_ground(R, r - R, mu);
      const double mu_s_ground = shared_math::f64::skylut_zenith_cosine_at_distance(R, r - R, mu, mu_s, nu, d);
      const atmosphere::Rgb sun = direct_sun(integrator, 0.0, std::acos(mu_s_ground) / kDeg, mu_s_ground);
      for (int c = 0; c < 3; ++c) l[c] += samples[i].transmittance[c] * a.ground_albedo[c] / std::numbers::pi * sun[c];
    }
    for (int c = 0; c < 3; ++c) e[c] += nodes[i].weight_sr * l[c];
  }
  return e;
}

MultipleSkyIrradiance multiple_sky_irradiance(const atmosphere::Atmosphere& atmosphere, const SurfaceGeometry& surface,
                                              const MultipleScatteringOptions& options, int zenith_nodes,
                                              int azimuth_nodes) {
  const double R = atmosphere.bottom_radius_m;
  const double h = std::max(surface.altitude_m, 0.0);
  const auto nodes = shared_math::irradiance_nodes(surface.normal_zenith_deg, surface.normal_azimuth_deg, zenith_nodes,
                                                   azimuth_nodes, shared_math::f64::skylut_horizon_mu(R, h));
  for (const auto& node : nodes)
    if (shared_math::f64::skylut_ray_hits_ground(R, h, std::cos(node.view_zenith_deg * kDeg)))
      throw std::invalid_argument("multiple_sky_irradiance: the surface (normal zenith " +
                                  std::to_string(surface.normal_zenith_deg) +
                                  " deg) sees the ground; allowed: surfaces that see only the sky");
  // The nodes on `options.threads` workers (0: hardware concurrency), each node's tracer on one
  // thread: with few paths per node the tracer's own threads would cost more than they save.
  std::vector<MultipleScatteringSample> samples(nodes.size());
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  const unsigned workers = std::max(1u, std::min<unsigned>(options.threads ? options.threads : hw,
                                                            static_cast<unsigned>(nodes.size())));
  std::vector<std::exception_ptr> failures(workers);  // a worker's exception, rethrown here
  const auto work = [&](unsigned first) {
    try {
      for (std::size_t i = first; i < nodes.size(); i += workers) {
        MultipleScatteringOptions o = options;
        o.seed = options.seed + i;
        o.threads = 1;
        const MultipleScatteringTracer tracer(atmosphere, o);
        samples[i] = tracer.evaluate(
            Geometry{surface.altitude_m, nodes[i].view_zenith_deg, surface.sun_zenith_deg, nodes[i].azimuth_deg});
      }
    } catch (...) {
      failures[first] = std::current_exception();
    }
  };
  // A worker that cannot be started (a resource limit) leaves its share to this thread.
  std::vector<std::thread> pool;
  std::vector<unsigned> here{0};
  for (unsigned t = 1; t < workers; ++t) {
    try {
      pool.emplace_back(work, t);
    } catch (const std::system_error&) {
      here.push_back(t);
    }
  }
  for (unsigned t : here) work(t);
  for (auto& t : pool) t.join();
  for (const auto& f : failures)
    if (f) std::rethrow_exception(f);
  MultipleSkyIrradiance out;
  out.paths_per_node = options.paths;
  out.nodes = static_cast<int>(nodes.size());
  atmosphere::Rgb variance{};
  for (std::size_t i = 0; i < nodes.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      const double w = nodes[i].weight_sr;
      out.irradiance[c] += w * samples[i].multiple.radiance[c];
      variance[c] += w * w * samples[i].multiple.standard_error[c] * samples[i].multiple.standard_error[c];
    }
  for (int c = 0; c < 3; ++c) out.standard_error[c] = std::sqrt(variance[c]);
  return out;
}

SkyIrradiance sky_irradiance(const ReferenceIntegrator& integrator, const SurfaceGeometry& surface,
                             const SkyIrradianceOptions& options) {
  if (!(options.tolerance > 0.0 && options.tolerance <= 0.1))
    throw std::invalid_argument("sky irradiance: tolerance = " + std::to_string(options.tolerance) +
                                " is out of range; allowed: (0, 0.1]");
  if (options.start_zenith_nodes < 1 || options.start_azimuth_nodes < 1 ||
      options.max_zenith_nodes < options.start_zenith_nodes)
    throw std::invalid_argument("sky irradiance: node counts must be at least 1 and the maximum at least the start");
  SkyIrradiance out;
  int nk = options.start_zenith_nodes, nj = options.start_azimuth_nodes;
  if (options.on_rule) options.on_rule(nk, nj);
  atmosphere::Rgb previous = sky_irradiance_at_rule(integrator, surface, nk, nj, options.threads);
  for (;;) {
    if (2 * nk > options.max_zenith_nodes) {
      out.converged = false;
      break;
    }
    nk *= 2;
    nj *= 2;
    if (options.on_rule) options.on_rule(nk, nj);
    const atmosphere::Rgb next = sky_irradiance_at_rule(integrator, surface, nk, nj, options.threads);
    double change = 0.0;
    for (int c = 0; c < 3; ++c)
      change = std::max(change, next[c] > 0.0 ? std::abs(next[c] - previous[c]) / next[c] : 0.0);
    out.irradiance = next;
    out.error_estimate = change + integrator.options().tolerance;
    previous = next;
    if (change <= options.tolerance) break;
  }
  if (!out.converged) {
    out.irradiance = previous;
    if (out.error_estimate == 0.0) out.error_estimate = 1.0;  // a single rule: no estimate
  }
  out.zenith_nodes = nk;
  out.azimuth_nodes = nj;
  out.sun_irradiance = direct_sun(integrator, surface.altitude_m, surface.sun_zenith_deg,
                                  shared_math::cosine_between_deg(surface.normal_zenith_deg, surface.normal_azimuth_deg,
                                                 surface.sun_zenith_deg, 0.0));
  return out;
}

}  // namespace skylut::reference
