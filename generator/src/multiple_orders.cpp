// The loop over scattering orders (Bruneton 2017, section 4 of "Precomputed Atmospheric
// Scattering: a New Implementation"): order 1 on the grid from the single-scattering kernel,
// then per order the scattering density, the ground irradiance and the radiance along the
// view rays (generator/kernels/multiple_orders.cl).
#include "multiple_orders.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

#include "skylut/lut_formats/texel_geometry.hpp"
#include "skylut_math/shared_math.hpp"

namespace skylut::generator::detail {
namespace {

constexpr int kNodesPerSegment = 8;
constexpr int kIrradianceMuSegments = 2;  // the ground irradiance's hemisphere: 16 x 16 nodes
constexpr int kIrradianceAzimuths = 16;

template <typename... Args>
void set_args(cl::Kernel& k, Args&&... args) {
  cl_uint i = 0;
  (k.setArg(i++, std::forward<Args>(args)), ...);
}

double run(cl::CommandQueue& q, const cl::Kernel& k, const cl::NDRange& global) {
  cl::Event e;
  q.enqueueNDRangeKernel(k, cl::NullRange, global, cl::NullRange, nullptr, &e);
  e.wait();
  return event_seconds(e);
}

std::vector<cl_float4> read(cl::CommandQueue& q, const cl::Buffer& b, std::size_t n) {
  std::vector<cl_float4> out(n);
  q.enqueueReadBuffer(b, CL_TRUE, 0, n * sizeof(cl_float4), out.data());
  return out;
}

// The sum of the orders above k, taken as a geometric series with the ratio of order k to
// order k - 1 (x_k r / (1 - r), r = x_k / x_k-1). The ratio is the share of the light that one
// more scattering keeps, nearly the same from order to order: on the earth preset it lies in
// 0.13-0.43 from order 6 on and moves by about 5 % per order, so the series' error is far below
// the orders it stands for (measured: stopping at order 7, within 0.076 % of the sum to 10^-6 in
// every texel; tests/test_multiple_scattering_bake.cpp). A ratio is capped at kMaxTailRatio,
// where a noisy one would blow the series up; 0 without order k - 1.
constexpr double kMaxTailRatio = 0.9;
double geometric_tail(double x_k, double x_prev) {
  if (!(x_prev > 0.0) || !(x_k > 0.0)) return 0.0;
  const double r = std::min(x_k / x_prev, kMaxTailRatio);
  return x_k * r / (1.0 - r);
}

}  // namespace

cl::Buffer orders_view_nodes(const OrdersInputs& in, const OrdersGrid& g, const atmosphere::Atmosphere& atmosphere,
                             const cl::Buffer& rows, std::size_t row_count, const cl::Buffer& nodes,
                             const cl::Buffer& node_count, int max_nodes, double& kernel_s) {
  cl::CommandQueue q = in.queue;
  cl::Buffer out(in.context, CL_MEM_READ_WRITE, row_count * std::size_t(max_nodes) * sizeof(OrdersNode));
  cl::Kernel k(in.program, "skylut_orders_view_nodes");
  set_args(k, rows, in.shell, cl_int(g.size_r), cl_int(g.size_mu), cl_float(g.altitude_min_m),
           float4(scattering_or_zero(atmosphere.rayleigh)), float4(scattering_or_zero(atmosphere.mie)), nodes,
           node_count, cl_int(max_nodes), out);
  kernel_s += run(q, k, cl::NDRange(std::size_t(max_nodes), row_count));
  return out;
}

OrdersResult iterate_orders(const atmosphere::Atmosphere& atmosphere, const OrdersInputs& in, const OrdersGrid& g) {
  namespace sm = shared_math::f32;
  OrdersResult out;
  cl::Context ctx = in.context;
  cl::CommandQueue q = in.queue;
  const std::size_t cells = g.cells();
  const int width = g.size_nu * g.size_mu_s, rows_n = g.size_r * g.size_mu;
  const cl::NDRange grid_range{static_cast<std::size_t>(width), static_cast<std::size_t>(rows_n)};

  // The radiance grid's rows (the table's mapping, from altitude_min_m to the top) and sun cosines.
  std::vector<ViewRay> rows = view_rays(lut_formats::view_texels(atmosphere, g.size_r, g.size_mu, g.altitude_min_m));
  std::vector<cl_float> mu_s(std::size_t(g.size_mu_s)), mu_s_per_row;
  for (int j = 0; j < g.size_mu_s; ++j)
    mu_s[std::size_t(j)] = sm::skylut_mu_s_orders_from_x(float(j) / float(g.size_mu_s - 1), g.mu_s_lo);
  for (int i = 0; i < g.size_r; ++i) mu_s_per_row.insert(mu_s_per_row.end(), mu_s.begin(), mu_s.end());
  cl::Buffer rows_buf(ctx, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, rows.size() * sizeof(ViewRay), rows.data());
  // The density's rows: the same altitudes, view zenith cosines uniform over [-1, 1]
  // (multiple_orders.cl; their length is not used).
  std::vector<ViewRay> density_rows;
  for (int i = 0; i < g.size_r; ++i)
    for (int j = 0; j < g.size_mu; ++j)
      density_rows.push_back({rows[std::size_t(i * g.size_mu)].altitude_m,
                              -1.0f + 2.0f * float(j) / float(g.size_mu - 1), 0.0f, 0.0f});
  cl::Buffer density_rows_buf(ctx, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, density_rows.size() * sizeof(ViewRay),
                              density_rows.data());
  cl::Buffer mus_buf(ctx, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, mu_s.size() * sizeof(cl_float), mu_s.data());
  cl::Buffer mus_rows_buf(ctx, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, mu_s_per_row.size() * sizeof(cl_float),
                          mu_s_per_row.data());

  // The rows' shared quadrature nodes (as the table's: skylut_view_ray_nodes).
  const int max_nodes = (in.segments + (in.segments + 1) / 2) * kNodesPerSegment;
  cl::Buffer nodes(ctx, CL_MEM_READ_WRITE, rows.size() * std::size_t(max_nodes) * sizeof(RayNode));
  cl::Buffer node_count(ctx, CL_MEM_READ_WRITE, rows.size() * sizeof(cl_int));
  cl::Kernel rk(in.program, "skylut_view_ray_nodes");
  set_args(rk, rows_buf, in.shell, in.gauss_legendre, cl_int(in.segments), cl_int(max_nodes), nodes, node_count);
  out.kernel_s += run(q, rk, cl::NDRange(rows.size()));
  const cl::Buffer density_nodes =
      orders_view_nodes(in, g, atmosphere, rows_buf, rows.size(), nodes, node_count, max_nodes, out.kernel_s);

  // Order 1: the single-scattering integrals (without phase and scattering coefficient) on the
  // grid, scaled by H / d as every radiance grid is (skylut_orders_sky).
  const atmosphere::Rgb sca_r = scattering_or_zero(atmosphere.rayleigh);
  const atmosphere::Rgb sca_m = scattering_or_zero(atmosphere.mie);
  const cl_int mie_type = atmosphere.mie_phase.type == atmosphere::PhaseType::henyey_greenstein ? 1 : 0;
  const cl_float mie_g = static_cast<cl_float>(atmosphere.mie_phase.g);
  const std::size_t bytes = cells * sizeof(cl_float4);
  cl::Buffer s_r(ctx, CL_MEM_READ_WRITE, bytes), s_m(ctx, CL_MEM_READ_WRITE, bytes);
  cl::Buffer s_r_log(ctx, CL_MEM_READ_WRITE, bytes), s_m_log(ctx, CL_MEM_READ_WRITE, bytes);
  cl::Buffer placeholder(ctx, CL_MEM_READ_WRITE, sizeof(cl_float4));
  {
    cl::Kernel sk(in.program, "skylut_single_scattering");
    const ScatteringLaunch launch{g.size_mu, g.size_mu_s, g.size_nu, 0, in.tau_size_mu, in.tau_size_r,
                                  in.segments, max_nodes, 3};
    set_args(sk, rows_buf, mus_rows_buf, launch, in.shell, in.optical_depth, in.gauss_legendre, nodes, node_count,
             s_r, s_m, placeholder, cl_int(0), cl_int(0), float4(sca_r), float4(sca_m), placeholder, placeholder,
             placeholder,
             cl_int(0), cl_int(0), cl_int(0), cl_int(0), cl_float(0), cl_float(0), placeholder);
    out.kernel_s += run(q, sk, grid_range);
  }
  std::vector<cl_float4> single_r = read(q, s_r, cells), single_m = read(q, s_m, cells);
  const float H = static_cast<float>(atmosphere.thickness_m());
  // L_1 with phase, for the convergence test, and the floor: 1e-4 of the brightest Rayleigh
  // single scattering per channel.
  std::vector<std::array<double, 3>> total(cells);
  std::array<double, 3> floor{0, 0, 0};
  for (int y = 0; y < rows_n; ++y) {
    const double scale = rows[std::size_t(y)].length_m / H;
    for (int x = 0; x < width; ++x) {
      const std::size_t i = std::size_t(y) * std::size_t(width) + std::size_t(x);
      const int i_nu = x / g.size_mu_s, i_mu_s = x % g.size_mu_s;
      const float mu = rows[std::size_t(y)].mu;
      const float nu = sm::skylut_nu_from_x(mu, mu_s[std::size_t(i_mu_s)], float(i_nu) / float(g.size_nu - 1));
      const float p_r = sm::skylut_rayleigh_phase(nu);
      const float p_m = mie_type == 1 ? sm::skylut_henyey_greenstein_phase(mie_g, nu)
                                      : sm::skylut_cornette_shanks_phase(mie_g, nu);
      for (int c = 0; c < 3; ++c) {
        const double ray = sca_r[c] * single_r[i].s[c] * scale * p_r;
        total[i][std::size_t(c)] = ray + sca_m[c] * single_m[i].s[c] * scale * p_m;
        floor[std::size_t(c)] = std::max(floor[std::size_t(c)], 1e-4 * ray);
      }
    }
  }
  // The logarithms the grids carry beside their values (skylut_orders_log).
  cl::Kernel log_kernel(in.program, "skylut_orders_logarithms");
  auto logarithms = [&](const cl::Buffer& value, const cl::Buffer& log_out) {
    set_args(log_kernel, value, log_out);
    out.kernel_s += run(q, log_kernel, cl::NDRange(cells));
  };
  logarithms(s_r, s_r_log);
  logarithms(s_m, s_m_log);

  // E_0: the direct sun at the ground.
  const std::size_t e_bytes = std::size_t(g.size_mu_s) * sizeof(cl_float4);
  cl::Buffer e_prev(ctx, CL_MEM_READ_WRITE, e_bytes), e_next(ctx, CL_MEM_READ_WRITE, e_bytes);
  cl::Kernel ek(in.program, "skylut_orders_ground_irradiance");
  auto ground_irradiance = [&](bool direct, const cl::Buffer& radiance, const cl::Buffer& radiance_log,
                               const cl::Buffer& mie, const cl::Buffer& mie_log, bool single, const cl::Buffer& e_out) {
    set_args(ek, mus_buf, in.shell, cl_int(direct ? 1 : 0), in.optical_depth, cl_int(in.tau_size_mu),
             cl_int(in.tau_size_r), radiance, radiance_log, mie, mie_log, cl_int(single ? 1 : 0), cl_int(g.size_r),
             cl_int(g.size_mu), cl_int(g.size_mu_s), cl_int(g.size_nu), cl_float(g.mu_s_lo), cl_float(g.altitude_min_m),
             float4(sca_r), float4(sca_m), mie_type, mie_g, in.gauss_legendre, cl_int(kIrradianceMuSegments),
             cl_int(kIrradianceAzimuths), e_out);
    out.kernel_s += run(q, ek, cl::NDRange(std::size_t(g.size_mu_s)));
  };
  ground_irradiance(true, s_r, s_r_log, s_m, s_m_log, true, e_prev);

  // The density's sphere quadrature per grid altitude, and the incoming radiance on it per
  // altitude and sun cosine (shared by every view direction there).
  const int directions = 2 * g.mu_segments * kNodesPerSegment * g.phi_count;
  cl::Buffer sphere(ctx, CL_MEM_READ_WRITE, std::size_t(g.size_r) * std::size_t(directions) * sizeof(cl_float4));
  cl::Buffer incoming(ctx, CL_MEM_READ_WRITE,
                      std::size_t(g.size_r * g.size_mu_s) * std::size_t(directions) * sizeof(cl_float4));
  {
    cl::Kernel nk(in.program, "skylut_orders_sphere_nodes");
    set_args(nk, rows_buf, cl_int(g.size_mu), in.shell, in.gauss_legendre, cl_int(g.mu_segments),
             cl_int(g.phi_count), sphere);
    out.kernel_s += run(q, nk, cl::NDRange(std::size_t(directions), std::size_t(g.size_r)));
  }
  const cl::NDRange incoming_range{std::size_t(directions), std::size_t(g.size_r * g.size_mu_s)};

  cl::Buffer density(ctx, CL_MEM_READ_WRITE, bytes), density_log(ctx, CL_MEM_READ_WRITE, bytes);
  // The radiance of two orders in turn (the previous and the one computed), with their logarithms.
  std::array<cl::Buffer, 2> radiance{cl::Buffer(ctx, CL_MEM_READ_WRITE, bytes),
                                     cl::Buffer(ctx, CL_MEM_READ_WRITE, bytes)};
  std::array<cl::Buffer, 2> radiance_log{cl::Buffer(ctx, CL_MEM_READ_WRITE, bytes),
                                         cl::Buffer(ctx, CL_MEM_READ_WRITE, bytes)};
  cl::Kernel ik(in.program, "skylut_orders_incoming");
  cl::Kernel mk(in.program, "skylut_orders_rayleigh_moments");
  cl::Buffer moments(ctx, CL_MEM_READ_WRITE, std::size_t(g.size_r * g.size_mu_s) * 7 * sizeof(cl_float4));
  cl::Kernel dk(in.program, "skylut_orders_density");
  cl::Kernel lk(in.program, "skylut_orders_radiance");
  std::vector<cl_float4> density_sum(cells, cl_float4{{0, 0, 0, 0}});
  // The previous order's density and radiance (the ratios of the geometric tail; order 1's
  // left at 0: no tail after order 2), and per cell the tail that the previous order predicted,
  // the radiance of the orders above it.
  std::vector<cl_float4> prev_j(cells, cl_float4{{0, 0, 0, 0}}), prev_l = prev_j;
  std::vector<std::array<double, 3>> tail(cells);
  // The previous order's radiance (order 1: the Rayleigh integral) and its logarithm.
  const cl::Buffer* prev = &s_r;
  const cl::Buffer* prev_log = &s_r_log;
  bool single = true;
  for (int k = 2; k <= in.max_orders; ++k) {
    // J_k from L_k-1 and E_k-2; then E_k-1 from L_k-1; then L_k from J_k.
    set_args(ik, rows_buf, mus_buf, in.shell, in.optical_depth, cl_int(in.tau_size_mu), cl_int(in.tau_size_r),
             *prev, *prev_log, single ? s_m : placeholder, single ? s_m_log : placeholder, cl_int(single ? 1 : 0),
             e_prev, cl_int(g.size_r), cl_int(g.size_mu), cl_int(g.size_mu_s), cl_int(g.size_nu),
             cl_float(g.mu_s_lo), cl_float(g.altitude_min_m), float4(sca_r), float4(sca_m), mie_type, mie_g,
             float4(atmosphere.ground_albedo), sphere, incoming);
    out.kernel_s += run(q, ik, incoming_range);
    set_args(mk, sphere, cl_int(directions), cl_int(g.size_mu_s), incoming, moments);
    out.kernel_s += run(q, mk, cl::NDRange(std::size_t(g.size_r * g.size_mu_s)));
    set_args(dk, density_rows_buf, mus_buf, in.shell, cl_int(g.size_mu), cl_int(g.size_mu_s), cl_int(g.size_nu),
             float4(sca_r), float4(sca_m), mie_type, mie_g, sphere, cl_int(directions), incoming, moments, density,
             density_log);
    out.kernel_s += run(q, dk, grid_range);
    ground_irradiance(false, *prev, *prev_log, single ? s_m : placeholder, single ? s_m_log : placeholder, single,
                      e_next);
    std::swap(e_prev, e_next);
    const std::size_t next = prev == &radiance[0] ? 1 : 0;
    cl::Buffer& l_k = radiance[next];
    set_args(lk, rows_buf, mus_buf, in.shell, density, density_log, cl_int(g.size_r), cl_int(g.size_mu),
             cl_int(g.size_mu_s), cl_int(g.size_nu), cl_float(g.mu_s_lo), cl_float(g.altitude_min_m), float4(sca_r),
             float4(sca_m), density_nodes, node_count, cl_int(max_nodes), l_k, radiance_log[next]);
    out.kernel_s += run(q, lk, grid_range);

    std::vector<cl_float4> j = read(q, density, cells), l = read(q, l_k, cells);
    for (std::size_t i = 0; i < cells; ++i) {  // the grid holds L_k H / d
      const float scale = rows[i / std::size_t(width)].length_m / H;
      for (std::size_t c = 0; c < 3; ++c) l[i].s[c] *= scale;
    }
    double share = 0.0, change = 0.0;
    for (std::size_t i = 0; i < cells; ++i)
      for (std::size_t c = 0; c < 3; ++c) {
        density_sum[i].s[c] += j[i].s[c];
        total[i][c] += l[i].s[c];
        share = std::max(share, l[i].s[c] / std::max(total[i][c], floor[c]));
        // The estimate of the whole sum changes by this much: what order k added, less what the
        // previous order's tail predicted for it and beyond, plus the new tail.
        const double t = geometric_tail(l[i].s[c], prev_l[i].s[c]);
        change = std::max(change, std::abs(l[i].s[c] + t - tail[i][c]) / std::max(total[i][c] + t, floor[c]));
        tail[i][c] = t;
      }
    out.orders = k;
    out.order_share.push_back(share);
    if (k > 2) out.tail_change.push_back(change);
    if (in.progress) in.progress(double(k - 1) / double(in.max_orders - 1));
    prev = &l_k;
    prev_log = &radiance_log[next];
    single = false;
    const bool converged = share < in.tolerance || (k > 2 && change < in.tolerance);
    if (converged || k == in.max_orders) {
      // The orders above k as a geometric series per cell: J_k r / (1 - r), r = J_k / J_k-1.
      for (std::size_t i = 0; i < cells; ++i)
        for (std::size_t c = 0; c < 3; ++c)
          density_sum[i].s[c] += static_cast<float>(geometric_tail(j[i].s[c], prev_j[i].s[c]));
      out.converged = converged;
      break;
    }
    prev_j = std::move(j);
    prev_l = std::move(l);
  }
  out.density_sum = cl::Buffer(ctx, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, bytes, density_sum.data());
  out.density_sum_log = cl::Buffer(ctx, CL_MEM_READ_WRITE, bytes);
  logarithms(out.density_sum, out.density_sum_log);
  return out;
}

}  // namespace skylut::generator::detail
