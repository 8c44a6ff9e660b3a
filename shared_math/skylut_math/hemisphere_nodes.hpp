// The irradiance quadrature's nodes as view geometries (hemisphere_quadrature.glsl's rule), for
// the C++ users of it: the CPU sampler's sky_irradiance and the reference's. The frame and the
// angles are computed in double; each node is a view ray from the surface (zenith angle and
// azimuth from the sun's, degrees, as `skylut eval` takes them) with its weight in sr (the
// rule's weight times the piece's length, cos(theta) sin(theta) and 2 pi / m), so that E = sum of weight * L.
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
  double weight_sr = 0.0;    // (hi - lo) w_k cos(theta_k) sin(theta_k) 2 pi / m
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
// normal_azimuth_deg (from the sun's), the sun at sun_zenith_deg; zenith_nodes (Fejer, in
// cos theta about the normal) x azimuth_nodes (trapezoidal), each at least 1. horizon_mu: the
// camera's horizon cosine (skylut_horizon_mu; 0 on the ground); each azimuth line is cut
// where it crosses it and each piece gets zenith_nodes nodes.
inline std::vector<IrradianceNode> irradiance_nodes(double normal_zenith_deg, double normal_azimuth_deg,
                                                    double sun_zenith_deg, int zenith_nodes, int azimuth_nodes,
                                                    double horizon_mu = 0.0) {
  if (zenith_nodes < 1 || azimuth_nodes < 1)
    throw std::invalid_argument("irradiance quadrature: node counts must be at least 1 (got " +
                                std::to_string(zenith_nodes) + " x " + std::to_string(azimuth_nodes) + ")");
  using V = std::array<double, 3>;
  const double deg = std::numbers::pi / 180.0;
  const auto dot = [](const V& a, const V& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; };
  const auto unit = [&](V a) {
    const double l = std::sqrt(dot(a, a));
    return V{a[0] / l, a[1] / l, a[2] / l};
  };
  const double nz = normal_zenith_deg * deg, na = normal_azimuth_deg * deg, sz = sun_zenith_deg * deg;
  const V n{std::sin(nz) * std::cos(na), std::sin(nz) * std::sin(na), std::cos(nz)};
  const V sun{std::sin(sz), 0.0, std::cos(sz)};
  // t1: the sun's direction in the surface's plane (azimuth node 0 lies in the plane of the
  // normal and the sun), else the zenith's, else any.
  const auto in_plane = [&](const V& a) {
    const double d = dot(a, n);
    return V{a[0] - d * n[0], a[1] - d * n[1], a[2] - d * n[2]};
  };
  V t1 = in_plane(sun);
  if (dot(t1, t1) < 1e-12) t1 = in_plane(V{0.0, 0.0, 1.0});
  if (dot(t1, t1) < 1e-12) t1 = in_plane(V{1.0, 0.0, 0.0});
  t1 = unit(t1);
  const V t2{n[1] * t1[2] - n[2] * t1[1], n[2] * t1[0] - n[0] * t1[2], n[0] * t1[1] - n[1] * t1[0]};
  // The camera's horizon: the rule splits each azimuth line where it crosses it
  // (skylut_horizon_crossing).
  std::vector<IrradianceNode> nodes;
  nodes.reserve(static_cast<std::size_t>(zenith_nodes) * azimuth_nodes * 3);
  const double m = azimuth_nodes;
  for (int j = 0; j < azimuth_nodes; ++j) {
    const double phi = f64::skylut_irradiance_azimuth(j, m);
    V line{};  // the line's direction in the surface's plane
    for (int i = 0; i < 3; ++i) line[i] = std::cos(phi) * t1[i] + std::sin(phi) * t2[i];
    // Cuts in theta (the angle from the normal): the pieces are integrated in theta, where the
    // integrand L cos(theta) sin(theta) is smooth up to the normal (in c it has a square-root
    // branch there that only the whole azimuth circle cancels).
    const double half_pi = std::numbers::pi / 2.0;
    double cuts[4] = {0.0, half_pi, half_pi, half_pi};
    int pieces = 1;
    {
      const double c_hi = f64::skylut_horizon_crossing(n[2], line[2], horizon_mu, 0);
      const double c_lo = f64::skylut_horizon_crossing(n[2], line[2], horizon_mu, 1);
      if (c_hi >= 0.0) cuts[pieces++] = std::acos(c_hi);
      if (c_lo >= 0.0 && c_lo < c_hi) cuts[pieces++] = std::acos(c_lo);
      cuts[pieces] = half_pi;
    }
    for (int p = 0; p < pieces; ++p) {
      const double a = cuts[p], b = cuts[p + 1];
      for (int k = 0; k < zenith_nodes; ++k) {
        const double theta = a + (b - a) * f64::skylut_fejer_node(k, zenith_nodes);
        const double c = std::cos(theta), s = std::sin(theta);
        const double w = (b - a) * f64::skylut_fejer_weight(k, zenith_nodes) * c * s * 2.0 * std::numbers::pi / m;
        V d{};
        for (int i = 0; i < 3; ++i) d[i] = c * n[i] + s * line[i];
        IrradianceNode node;
        node.view_zenith_deg = std::acos(std::clamp(d[2], -1.0, 1.0)) / deg;
        node.azimuth_deg = std::atan2(d[1], d[0]) / deg;
        node.weight_sr = w;
        nodes.push_back(node);
      }
    }
  }
  return nodes;
}

}  // namespace skylut::shared_math
