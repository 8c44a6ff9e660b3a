// Monte Carlo path tracer for the multiple-scattering reference (docs/reference.md "Multiple
// scattering"). Radiance at the camera, per channel c (monochromatic paths):
//   L = sum over orders k of E[ beta_k p(d_k . s) T(x_k -> sun) E_c ]   (next-event estimation),
// with x_1 drawn along the view ray from a tabulated pdf and weighted by T(0, x_1) sigma_s / pdf,
// later vertices by forced collisions along each segment (any pdf q, weight T sigma_s / q: every
// path adds to every order, which keeps thin air's variance low) or, with probability 1/2 where
// the segment ends on the ground, by the ground (Lambertian: weight 2 T albedo, cosine-distributed
// directions). Transmittances are ratio-tracking estimates (Novak et al. 2014), unbiased like
// the rest; the energy balance traces photons by delta tracking (Woodcock et al. 1965).
#include "skylut/reference/multiple_scattering.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <thread>

#include "skylut_math/shared_math.hpp"

namespace skylut::reference {
namespace {

namespace sm = shared_math::f64;
constexpr double kPi = std::numbers::pi;
constexpr long kBlockPaths = 4096;  // paths per independently seeded block
constexpr double kRouletteShare = 0.05;  // Russian roulette below this share of the first weight

struct V3 {
  double x = 0, y = 0, z = 0;
};
V3 operator+(V3 a, V3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
V3 operator*(double s, V3 a) { return {s * a.x, s * a.y, s * a.z}; }
double dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
double norm(V3 a) { return std::sqrt(dot(a, a)); }
V3 normalized(V3 a) { return (1.0 / norm(a)) * a; }

// The direction at cosine mu from `axis` and azimuth phi around it (Frisvad 2012's basis).
V3 around(V3 axis, double mu, double phi) {
  const double sign = std::copysign(1.0, axis.z);
  const double a = -1.0 / (sign + axis.z), b = axis.x * axis.y * a;
  const V3 t1{1.0 + sign * axis.x * axis.x * a, sign * b, -sign * axis.x};
  const V3 t2{b, sign + axis.y * axis.y * a, -axis.y};
  const double s = std::sqrt(std::max(0.0, 1.0 - mu * mu));
  return normalized(mu * axis + (s * std::cos(phi)) * t1 + (s * std::sin(phi)) * t2);
}

// splitmix64 (Steele et al. 2014): decorrelated seeds for the blocks.
std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// xoshiro256** (Blackman & Vigna 2018), uniform doubles in [0, 1) from the top 53 bits.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) {
    for (auto& s : s_) s = seed = splitmix64(seed);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1p-53; }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t next() {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9, t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }
  std::uint64_t s_[4];
};

// The atmosphere of one colour channel: coefficients at density 1 and the profiles.
class Channel {
 public:
  Channel(const atmosphere::Atmosphere& a, int c) {
    R_ = a.bottom_radius_m;
    H_ = a.thickness_m();
    if (a.rayleigh.present) {
      rs_ = a.rayleigh.scattering_per_m[c];
      re_ = a.rayleigh.extinction_per_m[c];
    }
    if (a.mie.present) {
      ms_ = a.mie.scattering_per_m[c];
      me_ = a.mie.extinction_per_m[c];
    }
    if (a.absorption.present) ae_ = a.absorption.extinction_per_m[c];
    inv_hr_ = a.rayleigh.density.inverse_scale_height_per_m();
    inv_hm_ = a.mie.density.inverse_scale_height_per_m();
    const auto& layer = a.absorption.density;
    inv_ha_ = layer.inverse_scale_height_per_m();
    center_a_ = layer.tent_center_altitude_m();
    inv_wa_ = layer.tent_inverse_half_width_per_m();
    // Every profile is <= 1 in the shell (exponential and constant at the ground, the tent at
    // its peak), so the sum of the coefficients bounds sigma_t everywhere.
    majorant_ = re_ + me_ + ae_;
    albedo_ = a.ground_albedo[c];
    irradiance_ = a.solar_irradiance[c];
    g_ = a.mie_phase.g;
    cornette_shanks_ = a.mie_phase.type == atmosphere::PhaseType::cornette_shanks;
  }

  double R() const { return R_; }
  double H() const { return H_; }
  double majorant() const { return majorant_; }
  double albedo() const { return albedo_; }
  double irradiance() const { return irradiance_; }

  double altitude(V3 p) const { return std::clamp(norm(p) - R_, 0.0, H_); }

  // Scattering coefficients (Rayleigh, Mie) and extinction at altitude h, 1/m.
  void coefficients(double h, double& s_r, double& s_m, double& e) const {
    const double rho_r = sm::skylut_density(inv_hr_, h), rho_m = sm::skylut_density(inv_hm_, h);
    s_r = rs_ * rho_r;
    s_m = ms_ * rho_m;
    e = re_ * rho_r + me_ * rho_m;
    if (ae_ > 0.0) e += ae_ * sm::skylut_profile_density(inv_ha_, center_a_, inv_wa_, h);
  }

  // The scatterers' mixed phase function at cosine mu, weights s_r and s_m.
  double phase(double s_r, double s_m, double mu) const {
    const double s = s_r + s_m;
    if (!(s > 0.0)) return 0.0;
    return (s_r * sm::skylut_rayleigh_phase(mu) + s_m * mie_phase(mu)) / s;
  }
  double mie_phase(double mu) const {
    return cornette_shanks_ ? sm::skylut_cornette_shanks_phase(g_, mu)
                            : sm::skylut_henyey_greenstein_phase(g_, mu);
  }

  // A new direction around `d` for a scattering with weights s_r, s_m: Rayleigh sampled
  // exactly (inverse of its CDF (mu^3 + 3 mu + 4) / 8), Mie by Henyey-Greenstein (exact
  // inversion), which is also Cornette-Shanks's proposal. Returns the weight
  // phase / (pdf of the proposal), 1 but for Cornette-Shanks (at most 3 / (2 + g^2)).
  double sample_direction(double s_r, double s_m, V3 d, Rng& rng, V3& out) const {
    const double p_r = s_r / (s_r + s_m);
    double mu;
    if (rng.uniform() < p_r) {
      const double zeta = 8.0 * rng.uniform() - 4.0;  // mu^3 + 3 mu = zeta (Cardano)
      const double A = std::cbrt(0.5 * zeta + std::sqrt(0.25 * zeta * zeta + 1.0));
      mu = std::clamp(A - 1.0 / A, -1.0, 1.0);
    } else if (std::abs(g_) < 1e-9) {
      mu = 2.0 * rng.uniform() - 1.0;
    } else {  // Henyey & Greenstein 1941 inverted (Pharr et al., PBRT 3rd ed. 11.3.1)
      const double u = rng.uniform();
      const double q = (1.0 - g_ * g_) / (1.0 - g_ + 2.0 * g_ * u);
      mu = std::clamp((1.0 + g_ * g_ - q * q) / (2.0 * g_), -1.0, 1.0);
    }
    out = around(d, mu, 2.0 * kPi * rng.uniform());
    if (!cornette_shanks_) return 1.0;
    const double proposal = p_r * sm::skylut_rayleigh_phase(mu) + (1.0 - p_r) * sm::skylut_henyey_greenstein_phase(g_, mu);
    return phase(s_r, s_m, mu) / proposal;
  }

  // Distance from p along d to the end of the shell (ground or top); sets `ground`.
  double boundary(V3 p, V3 d, bool& ground) const {
    const double r = norm(p), h = std::clamp(r - R_, 0.0, H_), mu = std::clamp(dot(p, d) / r, -1.0, 1.0);
    ground = sm::skylut_ray_hits_ground(R_, h, mu);
    return ground ? sm::skylut_distance_to_ground(R_, h, mu) : sm::skylut_distance_to_top(R_, H_, h, mu);
  }

  // Delta tracking: distance to the next real collision in [0, length), or -1 if none.
  double free_path(V3 p, V3 d, double length, Rng& rng, long& evaluations) const {
    if (!(majorant_ > 0.0)) return -1.0;
    double t = 0.0;
    for (;;) {
      t -= std::log1p(-rng.uniform()) / majorant_;
      if (t >= length) return -1.0;
      double s_r, s_m, e;
      coefficients(altitude(p + t * d), s_r, s_m, e);
      ++evaluations;
      if (rng.uniform() * majorant_ < e) return t;
    }
  }

  // A collision distance in [0, length) from the mixture of a uniform pdf and a truncated
  // exponential of rate sigma_max (near the densest air it follows sigma_t T, and the uniform
  // half bounds the weight where the air is thin); returns its pdf, 1/m.
  double sample_collision(double length, Rng& rng, double& t) const {
    const double lambda = majorant_;
    const double tail = lambda > 0.0 ? -std::expm1(-lambda * length) : 0.0;  // 1 - exp(-lambda L)
    if (!(tail > 0.0)) {  // no air on this channel: uniform
      t = rng.uniform() * length;
      return 1.0 / length;
    }
    if (rng.uniform() < 0.5) {
      t = rng.uniform() * length;
    } else {
      t = -std::log1p(-rng.uniform() * tail) / lambda;
      t = std::min(t, length);
    }
    const double exponential = tail > 0.0 ? lambda * std::exp(-lambda * t) / tail : 0.0;
    return 0.5 / length + 0.5 * exponential;
  }

  // Ratio tracking: an unbiased estimate of the transmittance over [0, length) along d.
  double transmittance(V3 p, V3 d, double length, Rng& rng, long& evaluations) const {
    if (!(majorant_ > 0.0)) return 1.0;
    double t = 0.0, T = 1.0;
    for (;;) {
      t -= std::log1p(-rng.uniform()) / majorant_;
      if (t >= length) return T;
      double s_r, s_m, e;
      coefficients(altitude(p + t * d), s_r, s_m, e);
      ++evaluations;
      T *= 1.0 - e / majorant_;
    }
  }

  // Transmittance from p to the sun (0 behind the ground).
  double to_sun(V3 p, V3 s, Rng& rng, long& evaluations) const {
    bool ground;
    const double length = boundary(p, s, ground);
    return ground ? 0.0 : transmittance(p, s, length, rng, evaluations);
  }

 private:
  double R_ = 0, H_ = 0;
  double rs_ = 0, re_ = 0, ms_ = 0, me_ = 0, ae_ = 0;
  double inv_hr_ = 0, inv_hm_ = 0, inv_ha_ = 0, center_a_ = 0, inv_wa_ = 0;
  double majorant_ = 0, albedo_ = 0, irradiance_ = 0, g_ = 0;
  bool cornette_shanks_ = true;
};

// The pdf of the first vertex along the view ray: piecewise constant over kBins equal bins,
// proportional to sigma_s exp(-tau) at the bin centres (any positive pdf keeps the estimate
// unbiased; this one keeps its variance low).
class ViewPdf {
 public:
  static constexpr int kBins = 1024;
  ViewPdf(const Channel& ch, V3 p, V3 d, double length) : length_(length) {
    cdf_.assign(kBins + 1, 0.0);
    const double dt = length / kBins;
    double tau = 0.0;
    for (int i = 0; i < kBins; ++i) {
      double s_r, s_m, e;
      ch.coefficients(ch.altitude(p + ((i + 0.5) * dt) * d), s_r, s_m, e);
      const double w = (s_r + s_m) * std::exp(-(tau + 0.5 * e * dt));
      tau += e * dt;
      // A floor keeps every bin possible, so the estimate stays unbiased where the table
      // underestimates the integrand.
      cdf_[i + 1] = cdf_[i] + std::max(w, 0.0);
    }
    const double floor = 1e-6 * cdf_[kBins] / kBins;
    for (int i = 0; i <= kBins; ++i) cdf_[i] += floor * i;
  }
  bool empty() const { return !(cdf_.back() > 0.0) || !(length_ > 0.0); }
  // Draws t and returns its pdf (1/m).
  double sample(Rng& rng, double& t) const {
    const double u = rng.uniform() * cdf_.back();
    const int i = std::clamp(static_cast<int>(std::upper_bound(cdf_.begin(), cdf_.end(), u) - cdf_.begin()) - 1, 0, kBins - 1);
    const double dt = length_ / kBins;
    t = (i + rng.uniform()) * dt;
    return (cdf_[i + 1] - cdf_[i]) / (cdf_.back() * dt);
  }

 private:
  double length_;
  std::vector<double> cdf_;
};

struct Sums {
  std::vector<double> order_sum, order_sq;  // per order
  double multiple_sum = 0, multiple_sq = 0;
  long evaluations = 0;
  void add(const Sums& o) {
    for (std::size_t k = 0; k < order_sum.size(); ++k) {
      order_sum[k] += o.order_sum[k];
      order_sq[k] += o.order_sq[k];
    }
    multiple_sum += o.multiple_sum;
    multiple_sq += o.multiple_sq;
    evaluations += o.evaluations;
  }
};

// Runs `blocks` seeded blocks on `threads` threads; block results are summed in block order,
// so the result does not depend on the thread count.
template <class Block>
std::vector<Sums> run_blocks(long first, long count, unsigned threads, const Block& block) {
  std::vector<Sums> out(static_cast<std::size_t>(count));
  std::atomic<long> next{0};
  auto work = [&] {
    for (long i; (i = next.fetch_add(1)) < count;) out[static_cast<std::size_t>(i)] = block(first + i);
  };
  std::vector<std::thread> pool;
  const unsigned n = static_cast<unsigned>(std::min<long>(threads, std::max(1L, count)));
  for (unsigned t = 1; t < n; ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  return out;
}

double standard_error(double sum, double sq, long n) {
  if (n < 2) return std::numeric_limits<double>::infinity();
  const double nn = static_cast<double>(n);
  return std::sqrt(std::max(0.0, sq - sum * sum / nn) / (nn * (nn - 1.0)));
}

}  // namespace

MultipleScatteringTracer::MultipleScatteringTracer(const atmosphere::Atmosphere& atmosphere,
                                                   MultipleScatteringOptions options)
    : atmosphere_(atmosphere), options_(options) {
  atmosphere::validate_atmosphere(atmosphere_, atmosphere_.name.empty() ? "atmosphere" : atmosphere_.name);
  if (options_.paths < 1)
    throw std::invalid_argument("paths = " + std::to_string(options_.paths) + " is out of range; allowed: >= 1");
  if (options_.max_order < 2 || options_.max_order > 1000)
    throw std::invalid_argument("max_order = " + std::to_string(options_.max_order) +
                                " is out of range; allowed: 2 to 1000");
  if (!(options_.target_relative_error >= 0.0 && options_.target_relative_error < 1.0))
    throw std::invalid_argument("target_relative_error = " + std::to_string(options_.target_relative_error) +
                                " is out of range; allowed: 0 (off) <= target < 1");
  if (options_.max_paths < options_.paths)
    throw std::invalid_argument("max_paths = " + std::to_string(options_.max_paths) +
                                " is out of range; allowed: >= paths = " + std::to_string(options_.paths));
  if (options_.threads > max_batch_threads())
    throw std::invalid_argument("threads = " + std::to_string(options_.threads) + " is out of range; allowed: 0 to " +
                                std::to_string(max_batch_threads()));
  if (options_.threads == 0) options_.threads = std::max(1u, std::thread::hardware_concurrency());
}

MultipleScatteringSample MultipleScatteringTracer::evaluate(const Geometry& g) const {
  validate_geometry(g);
  const atmosphere::Atmosphere& atm = atmosphere_;
  const double R = atm.bottom_radius_m, H = atm.thickness_m();
  const int K = options_.max_order;
  MultipleScatteringSample out;
  out.orders.assign(static_cast<std::size_t>(K), {});

  const double deg = kPi / 180.0;
  const double vz = g.view_zenith_deg * deg, sz = g.sun_zenith_deg * deg, az = g.azimuth_deg * deg;
  const V3 v{std::sin(vz) * std::cos(az), std::sin(vz) * std::sin(az), std::cos(vz)};
  const V3 s{std::sin(sz), 0.0, std::cos(sz)};
  const double h = std::max(g.altitude_m, 0.0);
  V3 camera{0.0, 0.0, R + h};
  // Above the top: start where the ray enters (shared math), or see nothing.
  const double entry_m = sm::skylut_entry_distance(R, H, h, v.z);
  if (entry_m < 0.0) {
    out.misses_atmosphere = true;
    return out;
  }
  camera = camera + entry_m * v;
  if (norm(camera) > R + H) camera = ((R + H) / norm(camera)) * camera;

  auto channel_blocks = [&](int c, long first, long count) {
    const Channel ch(atm, c);
    bool view_ground;
    const double view_length = ch.boundary(camera, v, view_ground);
    const ViewPdf pdf(ch, camera, v, view_length);
    const std::uint64_t seed = options_.seed;
    return run_blocks(first, count, options_.threads, [&](long b) {
      Sums sums;
      sums.order_sum.assign(static_cast<std::size_t>(K), 0.0);
      sums.order_sq.assign(static_cast<std::size_t>(K), 0.0);
      if (pdf.empty()) return sums;
      Rng rng(splitmix64(seed) ^ splitmix64(static_cast<std::uint64_t>(b) * 3 + static_cast<std::uint64_t>(c) + 1));
      std::vector<double> contrib(static_cast<std::size_t>(K));
      const double E = ch.irradiance();
      for (long path = 0; path < kBlockPaths; ++path) {
        std::fill(contrib.begin(), contrib.end(), 0.0);
        // Vertex 1 on the view ray.
        double t1;
        const double p1 = pdf.sample(rng, t1);
        V3 x = camera + t1 * v;
        double s_r, s_m, e;
        ch.coefficients(ch.altitude(x), s_r, s_m, e);
        double beta = ch.transmittance(camera, v, t1, rng, sums.evaluations) * (s_r + s_m) / p1;
        V3 d = v;
        bool on_ground = false;
        // Russian roulette (unbiased) once the throughput falls below this share of the first
        // vertex's: paths no longer escape (every segment has a forced collision), so this is
        // what ends them.
        const double beta_rr = kRouletteShare * beta;
        for (int k = 1; k <= K && beta > 0.0; ++k) {
          if (on_ground) {  // Lambertian: radiance albedo / pi times the sun's irradiance
            const V3 n = normalized(x);
            const double cos_sun = dot(n, s);
            if (cos_sun > 0.0)
              contrib[k - 1] = beta * (ch.albedo() / kPi) * cos_sun * ch.to_sun(x, s, rng, sums.evaluations) * E;
            beta *= ch.albedo();
            d = around(n, std::sqrt(rng.uniform()), 2.0 * kPi * rng.uniform());  // cosine-weighted
          } else {
            if (!(s_r + s_m > 0.0)) break;  // an absorbing-only point scatters nothing
            contrib[k - 1] = beta * ch.phase(s_r, s_m, dot(d, s)) * ch.to_sun(x, s, rng, sums.evaluations) * E;
            V3 next;
            beta *= ch.sample_direction(s_r, s_m, d, rng, next);
            d = next;
          }
          if (k == K || !(beta > 0.0)) break;
          if (beta < beta_rr) {
            if (rng.uniform() * beta_rr >= beta) break;
            beta = beta_rr;
          }
          // The next vertex: a segment that ends on the ground is reflected there (weight
          // 2 T, chosen with probability 1/2) or scatters in the air before (weight 2); one
          // that leaves through the top always scatters (a forced collision: light that
          // escapes adds nothing). The collision point is drawn from a mixture of a uniform
          // and a truncated exponential of rate sigma_max, weight sigma_s T / pdf.
          bool ground;
          const double length = ch.boundary(x, d, ground);
          if (!(length > 0.0)) break;  // leaving through the top from the top
          double branch = 1.0;
          if (ground) {
            branch = 2.0;
            if (rng.uniform() < 0.5) {
              beta *= branch * ch.transmittance(x, d, length, rng, sums.evaluations);
              x = x + length * d;
              x = (R / norm(x)) * x;  // exactly on the ground
              on_ground = true;
              continue;
            }
          }
          double t;
          const double q = ch.sample_collision(length, rng, t);
          const double T = ch.transmittance(x, d, t, rng, sums.evaluations);
          x = x + t * d;
          ch.coefficients(ch.altitude(x), s_r, s_m, e);
          beta *= branch * T * (s_r + s_m) / q;
          on_ground = false;
        }
        double multiple = 0.0;
        for (int k = 0; k < K; ++k) {
          sums.order_sum[k] += contrib[k];
          sums.order_sq[k] += contrib[k] * contrib[k];
          if (k >= 1) multiple += contrib[k];
        }
        sums.multiple_sum += multiple;
        sums.multiple_sq += multiple * multiple;
      }
      return sums;
    });
  };

  std::array<Sums, 3> total;
  for (auto& t : total) {
    t.order_sum.assign(static_cast<std::size_t>(K), 0.0);
    t.order_sq.assign(static_cast<std::size_t>(K), 0.0);
  }
  long blocks = (options_.paths + kBlockPaths - 1) / kBlockPaths;
  long done = 0;
  const long max_blocks = std::max(blocks, (options_.max_paths + kBlockPaths - 1) / kBlockPaths);
  for (;;) {
    for (int c = 0; c < 3; ++c)
      for (const Sums& s_block : channel_blocks(c, done, blocks - done)) total[c].add(s_block);
    done = blocks;
    const long n = done * kBlockPaths;
    bool met = true;
    for (int c = 0; c < 3; ++c) {
      const double mean = total[c].multiple_sum / static_cast<double>(n);
      const double se = standard_error(total[c].multiple_sum, total[c].multiple_sq, n);
      if (mean > 0.0 && se > options_.target_relative_error * mean) met = false;
    }
    if (options_.target_relative_error <= 0.0 || met || blocks >= max_blocks) break;
    blocks = std::min(2 * blocks, max_blocks);
  }
  const long n = done * kBlockPaths;
  out.paths = n;
  for (int c = 0; c < 3; ++c) {
    const double nn = static_cast<double>(n);
    for (int k = 0; k < K; ++k) {
      out.orders[k].radiance[c] = total[c].order_sum[k] / nn;
      out.orders[k].standard_error[c] = standard_error(total[c].order_sum[k], total[c].order_sq[k], n);
    }
    out.multiple.radiance[c] = total[c].multiple_sum / nn;
    out.multiple.standard_error[c] = standard_error(total[c].multiple_sum, total[c].multiple_sq, n);
    out.density_evaluations += total[c].evaluations;
    if (out.multiple.radiance[c] > 0.0) {
      out.multiple_error_estimate =
          std::max(out.multiple_error_estimate, 3.0 * out.multiple.standard_error[c] / out.multiple.radiance[c]);
      out.truncated_fraction =
          std::max(out.truncated_fraction, out.orders[K - 1].radiance[c] / out.multiple.radiance[c]);
    }
  }
  return out;
}

EnergyBalance MultipleScatteringTracer::energy_balance(double sun_zenith_deg, int channel) const {
  if (channel < 0 || channel > 2)
    throw std::invalid_argument("channel = " + std::to_string(channel) + " is out of range; allowed: 0, 1, 2");
  validate_geometry({0.0, 0.0, sun_zenith_deg, 0.0});
  const Channel ch(atmosphere_, channel);
  const double R = ch.R(), top = ch.R() + ch.H();
  const double sz = sun_zenith_deg * kPi / 180.0;
  const V3 s{std::sin(sz), 0.0, std::cos(sz)};
  const int K = options_.max_order;
  const long blocks = (options_.paths + kBlockPaths - 1) / kBlockPaths;
  // order_sum slots: 0 escaped, 1 absorbed in the air, 2 absorbed by the ground, 3 unfinished.
  const std::vector<Sums> parts = run_blocks(0, blocks, options_.threads, [&](long b) {
    Sums sums;
    sums.order_sum.assign(4, 0.0);
    sums.order_sq.assign(4, 0.0);
    Rng rng(splitmix64(options_.seed) ^ splitmix64(static_cast<std::uint64_t>(b) * 3 + channel + 1));
    const V3 down = -1.0 * s;
    for (long photon = 0; photon < kBlockPaths; ++photon) {
      // Uniform over the disc of radius `top` facing the sun, then onto the top sphere.
      const double rho = top * std::sqrt(rng.uniform()), phi = 2.0 * kPi * rng.uniform();
      const V3 offset = around(s, 0.0, phi);
      V3 x = rho * offset;
      x = x + std::sqrt(std::max(0.0, top * top - rho * rho)) * s;
      V3 d = down;
      double beta = 1.0, escaped = 0.0;
      int k = 0;
      for (;; ++k) {
        if (k >= K) {
          sums.order_sum[3] += beta;
          break;
        }
        bool ground;
        const double length = ch.boundary(x, d, ground);
        const double t = ch.free_path(x, d, length, rng, sums.evaluations);
        if (t >= 0.0) {
          x = x + t * d;
          double s_r, s_m, e;
          ch.coefficients(ch.altitude(x), s_r, s_m, e);
          const double albedo = (s_r + s_m) / e;
          sums.order_sum[1] += beta * (1.0 - albedo);
          beta *= albedo;
          if (!(s_r + s_m > 0.0)) break;
          V3 next;
          beta *= ch.sample_direction(s_r, s_m, d, rng, next);
          d = next;
        } else if (ground) {
          x = x + length * d;
          x = (R / norm(x)) * x;
          sums.order_sum[2] += beta * (1.0 - ch.albedo());
          beta *= ch.albedo();
          if (!(beta > 0.0)) break;
          d = around(normalized(x), std::sqrt(rng.uniform()), 2.0 * kPi * rng.uniform());
        } else {
          escaped = beta;
          break;
        }
      }
      sums.order_sum[0] += escaped;
      sums.order_sq[0] += escaped * escaped;
    }
    return sums;
  });
  Sums total;
  total.order_sum.assign(4, 0.0);
  total.order_sq.assign(4, 0.0);
  for (const Sums& p : parts) total.add(p);
  const long n = blocks * kBlockPaths;
  const double nn = static_cast<double>(n);
  EnergyBalance out;
  out.photons = n;
  out.escaped_fraction = total.order_sum[0] / nn;
  out.escaped_standard_error = standard_error(total.order_sum[0], total.order_sq[0], n);
  out.absorbed_air_fraction = total.order_sum[1] / nn;
  out.absorbed_ground_fraction = total.order_sum[2] / nn;
  out.unfinished_fraction = total.order_sum[3] / nn;
  return out;
}

}  // namespace skylut::reference
