// estimate_bake_bytes and default_max_bake_bytes (generator.hpp): a bake's memory, known from its
// sizes before any work, so one too large for the machine is refused instead of dying in
// std::bad_alloc after minutes.
#include <algorithm>

#include <unistd.h>

#include "multiple_orders.hpp"
#include "skylut/generator/generator.hpp"
#include "skylut/lut_formats/texel_geometry.hpp"

namespace skylut::generator {

std::uint64_t estimate_bake_bytes(const BakeOptions& o) {
  using u64 = std::uint64_t;
  constexpr u64 kFloat4 = 16, kFloat = 4, kViewRay = 16, kRayNode = 36, kNodesPerSegment = 8;
  // OpenClGenerator::bake: the transmittance grid is always computed (the scattering kernel
  // looks the sun's transmittance up in it): its texel geometry (ViewTexel, then ViewRay on the
  // host and on the device), the optical depth (device and host float4) and the table (RGB float).
  // The process itself with the OpenCL runtime loaded: measured 91.4 MiB peak RSS for a 64x16 /
  // 8x16x8x4 bake on PoCL 3 (CPU), rounded up.
  constexpr u64 kProcessBytes = u64(96) << 20;
  const u64 t = u64(o.transmittance_size_mu) * u64(o.transmittance_size_r);
  const u64 transmittance = t * (sizeof(lut_formats::ViewTexel) + 2 * kViewRay + 2 * kFloat4 + 3 * kFloat);
  if (!o.scattering) return kProcessBytes + transmittance;
  // Scattering: a float4 per texel and component on the device, two float4 host copies (read
  // back for both components), 3 floats per component in the table, a half copy (3 x 2 bytes per
  // component) when written as half, and the shared quadrature nodes per view ray (rows x
  // max_nodes RayNode, max_nodes = (S + ceil(S/2)) x 8 for S = samples / 8 segments).
  const u64 s = u64(o.scattering_size_r) * u64(o.scattering_size_mu) * u64(o.scattering_size_mu_s) *
                u64(o.scattering_size_nu);
  const u64 components = u64(o.rayleigh) + u64(o.mie);
  const u64 half = o.scattering_precision == lut_formats::Precision::float16 ? 6 : 0;
  const u64 rows = u64(o.scattering_size_r) * u64(o.scattering_size_mu);
  const u64 segments = u64(std::max(o.scattering_samples, 8)) / kNodesPerSegment;
  const u64 max_nodes = (segments + (segments + 1) / 2) * kNodesPerSegment;
  const u64 scattering = s * (components * (kFloat4 + 3 * kFloat + half) + 2 * kFloat4) +
                         rows * (max_nodes * kRayNode + 2 * kViewRay + sizeof(lut_formats::ViewTexel));
  // Multiple scattering (either method): its component per texel on the device and read back
  // (two float4), 3 floats in the table and its half copy; approx adds the Hillaire table
  // (float4 per value).
  const bool with_ms = o.multiple_scattering != MultipleScattering::none;
  const u64 component = with_ms ? s * (2 * kFloat4 + 3 * kFloat + half) : 0;
  const u64 multiple = o.multiple_scattering == MultipleScattering::approx
                           ? u64(o.multiple_scattering_size_h) * u64(o.multiple_scattering_size_mu_s) * kFloat4
                           : 0;
  // Iterated orders (multiple_orders.cpp): on the orders' grid, twelve float4 device buffers (the
  // two single-scattering integrals, the density, two radiances and the summed density, each with
  // its logarithm) and on the host seven float4 (the two integrals, the density sum, the two
  // reads per order and the previous order's two) and six doubles (the running total and the
  // tail); per altitude and sun cosine the incoming radiance per sphere direction (float4) and
  // the Rayleigh phase's 7 moments, per altitude the directions; per row of the orders' grid and
  // of the table the density's nodes.
  const detail::OrdersGrid grid;
  const u64 directions = 2 * u64(grid.mu_segments) * kNodesPerSegment * u64(grid.phi_count);
  const u64 orders = o.multiple_scattering == MultipleScattering::orders
                         ? u64(grid.cells()) * (12 * kFloat4 + 7 * kFloat4 + 6 * 8) +
                               u64(grid.size_r) * (u64(grid.size_mu_s) + 1) * directions * kFloat4 +
                               u64(grid.size_r) * u64(grid.size_mu_s) * 7 * kFloat4 +
                               (u64(grid.size_r) * u64(grid.size_mu) + rows) * max_nodes *
                                   sizeof(detail::OrdersNode)
                         : 0;
  return kProcessBytes + transmittance + scattering + component + multiple + orders;
}

std::uint64_t default_max_bake_bytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || page <= 0) return std::uint64_t(4) << 30;  // unknown: 4 GiB
  return std::uint64_t(pages) * std::uint64_t(page) / 2;
}

}  // namespace skylut::generator
