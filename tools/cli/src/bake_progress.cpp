// bake_progress (bake_progress.hpp).
#include "bake_progress.hpp"

#include <cstdio>

namespace skylut::cli {

generator::BakeProgress bake_progress(ProgressReporter& reporter, const generator::BakeOptions& o, const std::string& text_prefix) {
  if (!reporter.enabled()) return {};
  // Each table's share of the bake, estimated by its quadrature nodes: texels x nodes per ray.
  // An estimate only (a scattering node also reads transmittance): it decides when a tenth of
  // the bake has passed, not what the lines say.
  const double t_nodes = o.transmittance ? 1.0 * o.transmittance_size_mu * o.transmittance_size_r *
                                               o.transmittance_samples
                                         : 0.0;
  const double s_nodes = o.scattering ? 1.0 * o.scattering_size_r * o.scattering_size_mu * o.scattering_size_mu_s *
                                            o.scattering_size_nu * o.scattering_samples
                                      : 0.0;
  const double total = t_nodes + s_nodes > 0.0 ? t_nodes + s_nodes : 1.0;
  return [&reporter, t_nodes, s_nodes, total, text_prefix](const std::string& stage, double fraction) {
    double done = fraction;  // an unknown stage: its own fraction
    if (stage == "transmittance") done = fraction * t_nodes / total;
    else if (stage == "scattering") done = (t_nodes + fraction * s_nodes) / total;
    char percent[16];
    std::snprintf(percent, sizeof percent, " %3.0f %%", 100.0 * fraction);
    reporter.update(done, text_prefix + stage + percent);
  };
}

}  // namespace skylut::cli
