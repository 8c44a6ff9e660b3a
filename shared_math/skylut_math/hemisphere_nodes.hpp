// The irradiance quadrature's nodes as view geometries (hemisphere_quadrature.glsl's rule), for
// the C++ users of it: the CPU sampler's sky_irradiance and the reference's. The frame and the
// angles are computed in double; each node is a view ray from the surface (zenith angle and
// azimuth from the sun's, degrees, as `skylut eval` takes them) with its weight in sr (the
// rules' weights, sin(theta_z) and w . n), so that E = sum of weight * L. The sun does not move
// the nodes: the rows' azimuths start at the normal's.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "skylut_math/shared_math.hpp"

namespace skylut::shared_math {

struct IrradianceNode {
  double view_zenith_deg = 0.0;
  double azimuth_deg = 0.0;  // from the sun's azimuth
  double weight_sr = 0.0;    // theta and phi weights times sin(theta_z) and (w . n)
};

// Cosine between two directions given by zenith angle and azimuth, degrees (the law of
// cosines on the sphere), clamped to [-1, 1].
inline double cosine_between_deg(double zenith_a, double azimuth_a, double zenith_b, double azimuth_b) {
  const double deg = std::numbers::pi / 180.0;
  return std::clamp(std::cos(zenith_a * deg) * std::cos(zenith_b * deg) +
                        std::sin(zenith_a * deg) * std::sin(zenith_b * deg) * std::cos((azimuth_a - azimuth_b) * deg),
                    -1.0, 1.0);
}

// Nodes for a surface whose normal has zenith angle normal_zenith_deg and azimuth
// normal_azimuth_deg (from the sun's); zenith_nodes (Fejer, in the zenith angle, per piece) x
// azimuth_nodes (per row: trapezoidal on a whole circle, Fejer on an arc), each at least 1.
// horizon_mu: the camera's horizon cosine (skylut_horizon_mu; 0 on the ground), where the
// zenith pieces are cut.
inline std::vector<IrradianceNode> irradiance_nodes(double normal_zenith_deg, double normal_azimuth_deg,
                                                    int zenith_nodes, int azimuth_nodes, double horizon_mu = 0.0) {
  if (zenith_nodes < 1 || azimuth_nodes < 1)
    throw std::invalid_argument("irradiance quadrature: node counts must be at least 1 (got " +
                                std::to_string(zenith_nodes) + " x " + std::to_string(azimuth_nodes) + ")");
  const double deg = std::numbers::pi / 180.0;
  const double n_z = std::cos(normal_zenith_deg * deg);
  const double m = azimuth_nodes;
  // The rows' azimuth origin: the normal's, or the sun's for a normal along the zenith (as the
  // GLSL runtime's frame, skylut_irradiance_frame: the same threshold on n_h^2).
  const double n_h = std::sin(normal_zenith_deg * deg);
  const double origin_deg = n_h * n_h < 1e-10 ? 0.0 : normal_azimuth_deg;
  std::vector<IrradianceNode> nodes;
  nodes.reserve(static_cast<std::size_t>(zenith_nodes) * azimuth_nodes * 2);
  for (int piece = 0; piece < 4; ++piece) {
    // Zenith angles of the piece: mu from cut piece + 1 down to cut piece.
    const double a = std::acos(f64::skylut_irradiance_cut(piece + 1, n_z, horizon_mu));
    const double b = std::acos(f64::skylut_irradiance_cut(piece, n_z, horizon_mu));
    if (!(b > a)) continue;
    for (int k = 0; k < zenith_nodes; ++k) {
      const double theta = a + (b - a) * f64::skylut_fejer_node(k, zenith_nodes);
      const double mu = std::cos(theta), s = std::sin(theta);
      const double row_weight = (b - a) * f64::skylut_fejer_weight(k, zenith_nodes) * s;
      const double half = f64::skylut_irradiance_half_width(mu, n_z);
      if (!(half > 0.0)) continue;
      const bool whole = half >= std::numbers::pi;
      for (int j = 0; j < azimuth_nodes; ++j) {
        // Azimuth from the normal's: the trapezoidal rule on a whole row, Fejer on its arc.
        const double phi = whole ? f64::skylut_irradiance_azimuth(j, m)
                                 : -half + 2.0 * half * f64::skylut_fejer_node(j, azimuth_nodes);
        const double w_phi = whole ? 2.0 * std::numbers::pi / m : 2.0 * half * f64::skylut_fejer_weight(j, azimuth_nodes);
        const double facing = std::max(
            s * n_h * std::cos(phi) + mu * n_z, 0.0);  // w . n
        IrradianceNode node;
        node.view_zenith_deg = theta / deg;
        node.azimuth_deg = std::remainder(origin_deg + phi / deg, 360.0);  // in [-180, 180]
        node.weight_sr = row_weight * w_phi * facing;
        nodes.push_back(node);
      }
    }
  }
  return nodes;
}

}  // namespace skylut::shared_math
