// Multiple scattering by iterated orders (Bruneton 2017) on the generator's own grid
// (generator/kernels/multiple_orders.cl): the host side of the loop over orders. Private to the
// generator library.
#pragma once

#include <functional>
#include <vector>

#include <CL/opencl.hpp>

#include "kernel_args.hpp"
#include "skylut/atmosphere/atmosphere.hpp"

namespace skylut::generator::detail {

// The grid the orders are iterated on: the scattering table's altitude, view and view-sun axes
// over the whole atmosphere, and a sun axis over mu_s in [mu_s_lo, 1], 16 of its 30 cells below
// mu_s = 0.2 (skylut_x_mu_s_orders in shared math). Sizes measured
// against the Monte Carlo reference on 10 geometries (docs/accuracy.md "Iterated orders"; with the
// density still on the table's view axis):
// 24 x 64 x 48 x 8 cells took 2.1x the time for no better agreement (differences within the
// reference's 3 standard errors but for one twilight view, where these sizes were closer), and
// 2 x 8 x 32 directions instead of 2 x 8 x 16 moved no figure by more than 0.6 %.
struct OrdersGrid {
  int size_r = 16;
  int size_mu = 48;    // even: two halves split at the horizon
  int size_mu_s = 31;  // 15 k + 1: the sun axis's knee is node 16 (skylut_x_mu_s_orders)
  int size_nu = 8;
  // cos 110 deg: a point whose sun is lower is dark to well below 1e-4 of noon (the air lit
  // by a sun 20 deg below the horizon is over 290 km up); the axis clamps below it.
  float mu_s_lo = -0.342f;
  // The lowest row, 1 m up, not the ground: at h = 0 every ground-hitting ray has length 0 and
  // the view axis's ground half collapses to one direction (skylut_mu_ground_from_x: the
  // horizontal, the nadir when this was measured), which is
  // harmless for single scattering (its value there is the integrand at the camera, the same in
  // every direction) but not for the scattering density, which depends on the view direction.
  // Measured: rows from the ground left the orders 14 % (green) to 24 % (red) below the
  // reference's order 2 at 448 m, 2 deg below the horizontal; lookups below 1 m clamp to it.
  float altitude_min_m = 1.0f;
  int mu_segments = 1;  // the sphere's quadrature: 8-node Gauss-Legendre segments per half
  int phi_count = 16;   // and azimuth midpoints
  std::size_t cells() const { return std::size_t(size_r) * size_mu * size_mu_s * size_nu; }
};

struct OrdersInputs {
  cl::Context context;
  cl::CommandQueue queue;
  cl::Program program;
  cl::Device device;
  Shell shell;
  cl::Buffer gauss_legendre;  // the bake's nodes, weights and integration matrix
  cl::Buffer optical_depth;   // the transmittance table just baked
  int tau_size_mu = 0, tau_size_r = 0;
  int segments = 2;           // view-ray quadrature segments of 8 nodes
  int max_orders = 16;        // the last order computed, at most
  double tolerance = 1e-3;    // stop once the radiance's estimate changes by less than this share
  std::function<void(double)> progress;  // after each order: the fraction of max_orders done
};

struct OrdersResult {
  cl::Buffer density_sum;            // sum over k >= 2 of J_k on the grid (with the tail), float4 per cell
  cl::Buffer density_sum_log;        // its logarithm (skylut_orders_log), for the sun axis's mix
  int orders = 1;                    // the highest order computed
  std::vector<double> order_share;   // per order k >= 2: max over cells of L_k / (L_1 + ... + L_k)
  std::vector<double> tail_change;   // per order k >= 3: max over cells of the change of the
                                     // estimate L_1 + ... + L_k + tail by order k, as a share of it
  bool converged = false;            // one of the two fell below the tolerance by max_orders
  double kernel_s = 0.0;             // device time of all the orders' kernels
};

// skylut_orders_node (multiple_orders.cl): written and read by the kernels only; sizes buffers.
struct OrdersNode {
  cl_float4 weight_transmit;
  cl_int z0, y0;
  cl_float fz, fy, horizon_mu, t_m, radius_m, mu_t;
};
static_assert(sizeof(OrdersNode) == 48);

// Per row of `rows` (row_count of them) and node of skylut_view_ray_nodes (`nodes`, `node_count`,
// max_nodes per row): the nodes of the density's integral along the row's ray with their
// lookups' shared part on the density's grid `g` and the atmosphere's scattering coefficient
// (skylut_orders_view_nodes); adds its device time to kernel_s.
cl::Buffer orders_view_nodes(const OrdersInputs& in, const OrdersGrid& g, const atmosphere::Atmosphere& atmosphere,
                             const cl::Buffer& rows, std::size_t row_count, const cl::Buffer& nodes,
                             const cl::Buffer& node_count, int max_nodes, double& kernel_s);

// Iterates the orders k = 2, 3, ... until, in every cell (channel by channel, against a floor
// of 1e-4 of the brightest Rayleigh single scattering), order k adds less than `tolerance` of
// the radiance, or the estimate of the whole sum (the orders so far plus the orders above k as a
// geometric series, Aitken's extrapolation of a linearly converging sequence) changed by less
// than `tolerance` with order k; or until k reaches max_orders. The summed density includes the
// same series' tail.
OrdersResult iterate_orders(const atmosphere::Atmosphere& atmosphere, const OrdersInputs& in,
                            const OrdersGrid& grid);

}  // namespace skylut::generator::detail
