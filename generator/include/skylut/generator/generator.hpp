// The table generator: bakes the transmittance and single-scattering tables of an atmosphere
// (docs/lut_format.md) with OpenCL kernels built at run time for any OpenCL 1.2 device
// (PoCL on the CPU here), and writes a baked directory.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "skylut/atmosphere/atmosphere.hpp"
#include "skylut/lut_formats/lut_file.hpp"
#include "skylut/scene_profiles/scene_profile.hpp"

namespace skylut::generator {

// Name of the quadrature rule the kernels use (skylut:quadrature, docs/lut_format.md).
inline constexpr const char* kQuadratureRule = "gauss-legendre-8-geometric";

// No OpenCL platform/device, a kernel that fails to build (the message holds the build log),
// or an OpenCL call that fails.
class GeneratorError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Multiple scattering, the scattering table's multiple component (skylut bake
// --multiple-scattering, docs/lut_format.md "Multiple scattering"): `none` single scattering
// only; `approx` the fast approximation of Hillaire 2020 (a table over altitude x sun zenith,
// an isotropic source term integrated along every texel's ray); `orders` Bruneton 2017's
// iterated orders (their summed scattering density, integrated likewise).
enum class MultipleScattering { none, approx, orders };
const char* to_string(MultipleScattering method);
// "none", "approx" or "orders"; nullopt for anything else.
std::optional<MultipleScattering> parse_multiple_scattering(const std::string& text);

struct BakeOptions {
  bool transmittance = true;                 // write transmittance.exr
  bool scattering = true;                    // write scattering_rayleigh.exr / scattering_mie.exr
  int transmittance_size_mu = 512;           // view zenith texels (two halves)
  int transmittance_size_r = 128;            // altitude texels
  int scattering_size_r = 40;
  int scattering_size_mu = 112;              // even: two halves split at the horizon
  int scattering_size_mu_s = 40;             // sizes from the sweep in docs/accuracy.md
  int scattering_size_nu = 10;
  // Not used since mapping version 2 (every altitude's sun axis runs from its own horizon to
  // the zenith, and skylut:mu_s_min is the top's horizon); still validated for the CLI.
  double max_sun_zenith_deg = 120.0;
  int transmittance_samples = 64;            // quadrature nodes per ray, multiple of 8
  int scattering_samples = 16;               // quadrature nodes per view ray, multiple of 8
  lut_formats::Precision scattering_precision = lut_formats::Precision::float32;
  // none by default: ZIP saves 13 % of the bytes at ~6x the write time (docs/benchmarks.md).
  lut_formats::Compression compression = lut_formats::Compression::none;
  std::string device;                        // "" default; an index from list_devices() or a
                                             // case-insensitive substring of the device name
  // The scattering table's domain and components (docs/profiles.md; set by apply_profile).
  // A one-value range has one texel on its axis (its size must be 1).
  double altitude_min_m = 0.0;
  double altitude_max_m = -1.0;              // < 0: the top of the atmosphere
  double sun_zenith_min_deg = 0.0;
  double sun_zenith_max_deg = 180.0;
  bool rayleigh = true;                      // components of the scattering table
  bool mie = true;
  std::string profile_json;                  // recorded in the tables and the manifest
  // Single scattering only by default: the accuracy figures and tests of the single-scattering
  // tables compare them with the single-scattering reference.
  MultipleScattering multiple_scattering = MultipleScattering::none;
  int multiple_scattering_size_h = 32;       // the Hillaire table: altitudes, ground to top
  int multiple_scattering_size_mu_s = 64;    // sun zenith cosines, -1 to 1
  // Iterated orders: orders 2, 3, ... until, in every cell of the orders' grid, one adds less
  // than this share of the radiance or changes the estimate of the whole sum (the orders so far
  // plus the rest as a geometric series) by less than it; or until this order is reached.
  int multiple_scattering_max_orders = 16;
  double multiple_scattering_tolerance = 1e-3;
};

// `base` with a scene profile applied: validates the profile against the atmosphere
// (scene_profiles::validate_profile, throws scene_profiles::ProfileError) and sets the tables, domain, components,
// precision and the sizes the profile names (a fixed axis gets size 1).
BakeOptions apply_profile(BakeOptions base, const scene_profiles::SceneProfile& profile, const atmosphere::Atmosphere& atmosphere);

// Throws std::invalid_argument naming the option (as the CLI spells it), value and range.
void validate_bake_options(const BakeOptions& options);

struct BakeTiming {
  std::string device;                // "platform / device"
  double build_s = 0.0;              // program build (PoCL caches compiled kernels)
  double transmittance_kernel_s = 0; // device time from OpenCL profiling events
  double scattering_kernel_s = 0;
  // The Hillaire table or the orders, and the launches of the multiple component (0 without).
  double multiple_scattering_kernel_s = 0;
  int multiple_scattering_orders = 0;        // orders: the highest order computed (0 otherwise)
  // orders: per order k >= 2, the most it added to any cell's radiance, as a share of the sum
  // of orders 1 .. k (floor 1e-4 of the brightest Rayleigh single scattering)
  std::vector<double> multiple_scattering_order_share;
  // orders: per order k >= 3, the most it changed any cell's estimate of the whole sum (orders
  // 1 .. k plus the orders above k as a geometric series), as a share of the estimate
  std::vector<double> multiple_scattering_tail_change;
  double wall_s = 0.0;               // whole bake() call
  std::vector<std::string> warnings; // conditions under which the tables are known to be poor
  // The bake's check of its tables against the reference (bake_to_directory with
  // verify_samples > 0; docs/lut_format.md "verification").
  std::optional<lut_formats::Verification> verification;
};

// Warnings for an atmosphere the quadrature cannot resolve with these options: the shortest
// segment of a vertical ray must stay optically thin (optical depth <= 0.5 in every channel),
// or the scattering integral loses its accuracy (measured: coefficients x1000 give median
// errors of 69 % at the default 24 nodes). Also warns when float32 rounds radii by more than
// 1 % of the smallest scale height (altitudes near the ground unresolved). Empty when the bake
// is within the rule's range. The bake records these in the manifest ("warnings").
std::vector<std::string> quadrature_warnings(const atmosphere::Atmosphere& atmosphere, const BakeOptions& options);

struct BakedTables {
  std::optional<lut_formats::Table> transmittance;
  std::optional<lut_formats::Table> scattering;
  BakeTiming timing;
};

// stage ("transmittance", "scattering"), fraction done in [0, 1].
using BakeProgress = std::function<void(const std::string& stage, double fraction)>;

// "index: platform / device (type)" for every OpenCL device found (empty if none).
std::vector<std::string> list_opencl_devices();

class OpenClGenerator {
 public:
  // Picks the device (see BakeOptions::device; default: the first GPU, else the first device)
  // and builds the kernels. Throws GeneratorError.
  explicit OpenClGenerator(const std::string& device_selector = "");
  ~OpenClGenerator();
  OpenClGenerator(const OpenClGenerator&) = delete;
  OpenClGenerator& operator=(const OpenClGenerator&) = delete;

  const std::string& device_name() const;
  double build_seconds() const;

  // Validates the atmosphere and options, then bakes the requested tables in memory.
  BakedTables bake(const atmosphere::Atmosphere& atmosphere, const BakeOptions& options,
                   const BakeProgress& progress = {}) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Host memory a bake with these options needs at its peak, in bytes: every buffer the generator
// allocates (on a CPU OpenCL device its buffers are host memory too) and the table copies made
// to write them, plus the process with its OpenCL runtime (measured on PoCL). Computed from the
// sizes alone before any kernel runs; measured within 1 % above the peak RSS on PoCL (CPU).
std::uint64_t estimate_bake_bytes(const BakeOptions& options);
// The default --max-bytes: half of the physical memory (sysconf _SC_PHYS_PAGES x _SC_PAGE_SIZE),
// leaving the rest to the system and the other programs.
std::uint64_t default_max_bake_bytes();

struct DirectoryBakeOptions {
  bool wait = false;            // another bake holds the directory's lock: wait for it (else fail)
  std::uint64_t max_bytes = 0;  // refuse a bake whose estimate_bake_bytes exceeds this; 0: the default
  // Geometries the bake checks against the reference before committing (accuracy::verify_tables,
  // half from the twilight focus); 0 skips the verification.
  std::size_t verify_samples = 2000;
  std::uint64_t verify_seed = 20261218;
  // Refuse the bake (VerificationFailed; nothing written or replaced) when the verified radiance
  // p99 (all suns, floor 1e-4 x noon) exceeds this, in per cent; needs verify_samples > 0.
  std::optional<double> max_error_pct;
};

// The bake's verification measured more error than DirectoryBakeOptions::max_error_pct allows
// (`skylut bake --max-error` exits 4). `verification` holds what was measured.
class VerificationFailed : public std::runtime_error {
 public:
  VerificationFailed(const std::string& what, lut_formats::Verification measured)
      : std::runtime_error(what), verification(std::move(measured)) {}
  lut_formats::Verification verification;
};

// Bakes DIR/{transmittance,scattering}.exr and DIR/skylut.json (docs/lut_format.md
// "Atomicity"). Before any kernel runs: the options and sizes are validated, the memory estimate
// checked against max_bytes, DIR's lock taken (PARENT/.NAME.lock; another bake of DIR fails
// with a LutError naming it, or is waited for), dead bakes' temporaries removed, and a fresh
// sibling PARENT/.NAME.tmp-PID-N created (which proves the parent writable). The tables and the
// manifest are written there, tables kept from DIR (--tables) hard-linked (or copied) along with
// any other regular file DIR holds, and the directory is committed by one atomic swap with DIR
// (renameat2 RENAME_EXCHANGE; rename when DIR does not exist). A reader sees the old directory
// or the new one, never a mix; a failed or killed bake leaves DIR as it was.
BakeTiming bake_to_directory(const atmosphere::Atmosphere& atmosphere, const BakeOptions& options,
                             const std::filesystem::path& dir, const BakeProgress& progress = {},
                             const DirectoryBakeOptions& directory = {});

// `skylut bake --error-budget PCT`: the smallest tables (texel bytes) whose verified p99 meets a
// budget. The candidates scale every axis of both tables (a fixed axis stays 1, view axes stay
// even) by one factor from error_budget_factors(), and the quadrature nodes with it above 1;
// they are baked in memory and verified exactly as bake_to_directory verifies (the same seed and
// sample, so the chosen bake's manifest repeats the figure that chose it).
struct SizeTrial {
  double factor = 1.0;                 // the axes' scale against the options given
  BakeOptions options;                 // sizes and nodes of this candidate
  std::uint64_t texel_bytes = 0;       // both tables' texels as stored
  std::uint64_t estimate_bytes = 0;    // estimate_bake_bytes
  std::optional<lut_formats::Verification> verification;  // absent: over max_bytes, not baked
  double p99 = 0.0;                    // the judged p99 (relative), when baked
  bool meets = false;
};
struct ErrorBudgetChoice {
  BakeOptions chosen;
  std::vector<SizeTrial> trials;       // in the order tried
};
// Factors of the candidate ladder, ascending (1 is the options as given).
const std::vector<double>& error_budget_factors();
// The candidate for one factor.
BakeOptions scaled_bake_options(const BakeOptions& options, double factor);
// Bytes of the texels both tables hold with these options (what an engine uploads).
std::uint64_t table_texel_bytes(const BakeOptions& options);
// The budget is met or not yet found. Throws VerificationFailed (its verification the largest
// candidate tried) when no candidate within max_bytes (DirectoryBakeOptions::max_bytes, 0: the
// default) meets p99_pct; std::invalid_argument when verify_samples is 0.
// Starts at factor 1 and walks down while the budget is met, or up until it is.
ErrorBudgetChoice choose_error_budget_sizes(const atmosphere::Atmosphere& atmosphere, const BakeOptions& options,
                                            const DirectoryBakeOptions& directory, double p99_pct,
                                            const std::function<void(const SizeTrial&)>& on_trial = {},
                                            const BakeProgress& progress = {});

}  // namespace skylut::generator
