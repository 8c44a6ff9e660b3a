// `skylut bake`, `skylut info`, `skylut check`: thin wrappers over the generator and
// lut_formats libraries (option parsing of sizes and table lists lives here).
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <ostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "bake_progress.hpp"
#include "option_range.hpp"
#include "skylut/cli/cli_commands.hpp"
#include "skylut/generator/generator.hpp"
#include "skylut/lut_formats/atomic_file.hpp"
#include "skylut/atmosphere/number_text.hpp"
#include "skylut/scene_profiles/option_text.hpp"

namespace skylut::cli {
namespace {

// The largest axis a scene profile records (sizes.* in docs/profiles.md).
constexpr int kMaxAxisTexels = 4096;

// skylut::scene_profiles::parse_size / parse_range (option_text.hpp, shared with `skylut view`) as InputError.
// Every axis within [1, 4096], what a scene profile records and `check` reads back
// (scene_profiles::parse_profile_json): refused here, before any work, not after the bake.
std::vector<int> size_option(const std::string& flag, const std::string& text, std::size_t n, const char* shape,
                             const std::vector<const char*>& axes) {
  std::vector<int> v;
  try {
    v = scene_profiles::parse_size(flag, text, n, shape);
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }
  for (std::size_t i = 0; i < v.size(); ++i)
    if (v[i] < 1 || v[i] > kMaxAxisTexels)
      throw InputError(flag + " = '" + text + "': " + axes[i] + " = " + std::to_string(v[i]) +
                       " is outside [1, " + std::to_string(kMaxAxisTexels) + "] texels");
  return v;
}

// --max-bytes N[K|M|G] (binary multiples) -> bytes; 0 when absent (the default).
std::uint64_t max_bytes_option(const std::optional<std::string>& option) {
  if (!option) return 0;
  const std::string& text = *option;
  const std::string rejected = "--max-bytes = '" + text + "' is not a byte count; expected N, NK, NM or NG with N >= 1";
  std::size_t digits = 0;
  while (digits < text.size() && text[digits] >= '0' && text[digits] <= '9') ++digits;
  if (digits == 0 || digits > 15 || text.size() - digits > 1) throw InputError(rejected);
  std::uint64_t n = std::stoull(text.substr(0, digits));
  if (digits < text.size()) {
    const char unit = text[digits];
    const int shift = unit == 'K' || unit == 'k' ? 10 : unit == 'M' || unit == 'm' ? 20 : unit == 'G' || unit == 'g' ? 30 : -1;
    if (shift < 0) throw InputError(rejected);
    n <<= shift;
  }
  if (n == 0) throw InputError(rejected);
  return n;
}

scene_profiles::Range range_option(const std::string& flag, const std::string& text) {
  try {
    const auto [lo, hi] = scene_profiles::parse_range(flag, text, "0,2000");
    return {lo, hi};
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }
}

// The scattering table's domain as the flags give it, against the atmosphere: the flag as
// typed names a value outside it (the profile's own checks name its JSON fields).
void check_domain_flags(const BakeCommand& c, const atmosphere::Atmosphere& atmosphere) {
  const double top_m = atmosphere.thickness_m();
  if (c.altitude_m) require_in("--altitude", *c.altitude_m, 0.0, top_m);
  if (c.sun_zenith_deg) require_in("--sun-zenith", *c.sun_zenith_deg, 0.0, 180.0);
  if (!c.altitude_range.empty()) {
    const scene_profiles::Range r = range_option("--altitude-range", c.altitude_range);
    if (!(r.min >= 0.0 && r.max <= top_m))
      reject_value("--altitude-range", c.altitude_range, "must lie within [0, " + atmosphere::number_text(top_m) + "] m");
  }
  if (!c.sun_zenith_range.empty()) {
    const scene_profiles::Range r = range_option("--sun-zenith-range", c.sun_zenith_range);
    if (!(r.min >= 0.0 && r.max <= 180.0)) reject_value("--sun-zenith-range", c.sun_zenith_range, "must lie within [0, 180] deg");
  }
}

std::string size_text(const generator::BakeOptions& o) {
  char text[96];
  std::snprintf(text, sizeof text, "%dx%dx%dx%d", o.scattering_size_r, o.scattering_size_mu, o.scattering_size_mu_s,
                o.scattering_size_nu);
  return text;
}

// The error-budget search (generator::choose_error_budget_sizes), one stderr line per candidate.
generator::ErrorBudgetChoice choose_budget_sizes(const atmosphere::Atmosphere& atmosphere, const generator::BakeOptions& o,
                                                 const generator::DirectoryBakeOptions& directory, double pct, bool quiet,
                                                 std::ostream& err) {
  auto report = [&](const generator::SizeTrial& t) {
    if (quiet) return;
    char line[320];
    if (t.verification)
      std::snprintf(line, sizeof line,
                    "bake: error budget %.4g %%: %s scattering, %dx%d transmittance, %d/%d nodes (%.2f MiB of texels): "
                    "p99 %.3g %%, %s\n",
                    pct, size_text(t.options).c_str(), t.options.transmittance_size_mu, t.options.transmittance_size_r,
                    t.options.scattering_samples, t.options.transmittance_samples,
                    static_cast<double>(t.texel_bytes) / 1048576.0, 100.0 * t.p99, t.meets ? "meets it" : "over it");
    else
      std::snprintf(line, sizeof line,
                    "bake: error budget %.4g %%: %s scattering needs %llu bytes of memory, over --max-bytes: not tried\n",
                    pct, size_text(t.options).c_str(), static_cast<unsigned long long>(t.estimate_bytes));
    err << line;
  };
  try {
    generator::ErrorBudgetChoice choice = generator::choose_error_budget_sizes(atmosphere, o, directory, pct, report);
    if (!quiet)
      err << "bake: error budget " << pct << " %: chose " << size_text(choice.chosen) << " after "
          << choice.trials.size() << " candidates\n";
    return choice;
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  } catch (const generator::VerificationFailed& e) {
    throw AccuracyError(e.what());
  }
}

nlohmann::ordered_json budget_json(double pct, const generator::ErrorBudgetChoice& choice) {
  nlohmann::ordered_json j;
  j["p99_pct"] = pct;
  j["chosen"] = size_text(choice.chosen);
  j["tried"] = nlohmann::ordered_json::array();
  for (const generator::SizeTrial& t : choice.trials) {
    nlohmann::ordered_json r;
    r["factor"] = t.factor;
    r["size_scattering"] = size_text(t.options);
    r["size_transmittance"] = std::to_string(t.options.transmittance_size_mu) + "x" + std::to_string(t.options.transmittance_size_r);
    r["samples"] = t.options.scattering_samples;
    r["transmittance_samples"] = t.options.transmittance_samples;
    r["texel_bytes"] = t.texel_bytes;
    r["estimate_bytes"] = t.estimate_bytes;
    r["baked"] = t.verification.has_value();
    if (t.verification) r["p99"] = t.p99;
    r["meets"] = t.meets;
    j["tried"].push_back(r);
  }
  return j;
}

}  // namespace

scene_profiles::SceneProfile bake_profile(const BakeCommand& c) {
  scene_profiles::SceneProfile p;
  try {
    p = scene_profiles::load_profile(c.profile);
  } catch (const scene_profiles::ProfileError& e) {
    throw InputError(std::string("--profile: ") + e.what());
  }
  if (c.altitude_m) p.altitude_m = scene_profiles::Range{*c.altitude_m, *c.altitude_m};
  if (!c.altitude_range.empty()) p.altitude_m = range_option("--altitude-range", c.altitude_range);
  if (c.sun_zenith_deg) p.sun_zenith_deg = {*c.sun_zenith_deg, *c.sun_zenith_deg};
  if (!c.sun_zenith_range.empty()) p.sun_zenith_deg = range_option("--sun-zenith-range", c.sun_zenith_range);
  if (!c.components.empty()) {
    p.rayleigh = p.mie = false;
    std::stringstream list(c.components);
    for (std::string t; std::getline(list, t, ',');) {
      if (t == "rayleigh") p.rayleigh = true;
      else if (t == "mie") p.mie = true;
      else throw InputError("--components: unknown component '" + t + "'; allowed: rayleigh, mie");
    }
  }
  if (!c.tables.empty()) {
    p.transmittance = p.scattering = false;
    std::stringstream list(c.tables);
    for (std::string t; std::getline(list, t, ',');) {
      if (t == "transmittance") p.transmittance = true;
      else if (t == "scattering") p.scattering = true;
      else throw InputError("--tables: unknown table '" + t + "'; allowed: transmittance, scattering");
    }
  }
  if (c.camera_inside) p.camera_leaves_atmosphere = false;
  if (c.half) p.scattering_precision = lut_formats::Precision::float16;
  if (!c.size_transmittance.empty()) {
    const auto v = size_option("--size-transmittance", c.size_transmittance, 2, "MUxR (integers joined by 'x', e.g. 256x64)",
                               {"MU", "R"});
    p.transmittance_size_mu = v[0];
    p.transmittance_size_r = v[1];
  }
  if (!c.size_scattering.empty()) {
    const auto v = size_option("--size-scattering", c.size_scattering, 4, "RxMUxMU_SxNU (integers joined by 'x', e.g. 40x112x40x10)",
                               {"R", "MU", "MU_S", "NU"});
    p.scattering_size_r = v[0];
    p.scattering_size_mu = v[1];
    p.scattering_size_mu_s = v[2];
    p.scattering_size_nu = v[3];
  }
  return p;
}

void run_bake(const BakeCommand& c, std::ostream& out, std::ostream& err) {
  if (c.out_dir.empty()) throw InputError("--out DIR is required");
  generator::DirectoryBakeOptions directory;
  directory.wait = c.wait;
  directory.max_bytes = max_bytes_option(c.max_bytes);
  directory.verify_samples = c.verify;
  directory.verify_seed = c.verify_seed;
  if (c.max_error_pct && c.verify == 0) throw InputError("--max-error needs a verification: drop --verify 0");
  if (c.error_budget_pct) {
    if (c.verify == 0) throw InputError("--error-budget needs a verification: drop --verify 0");
    for (const auto& [flag, given] : {std::pair{"--size-scattering", !c.size_scattering.empty()},
                                      std::pair{"--size-transmittance", !c.size_transmittance.empty()},
                                      std::pair{"--samples", c.samples.has_value()},
                                      std::pair{"--transmittance-samples", c.transmittance_samples.has_value()}})
      if (given) throw InputError(std::string("--error-budget chooses the sizes and nodes itself: drop ") + flag);
  }
  directory.max_error_pct = c.max_error_pct;
  const atmosphere::Atmosphere atmosphere = load_atmosphere(c.atmosphere);
  check_domain_flags(c, atmosphere);
  const scene_profiles::SceneProfile profile = bake_profile(c);
  generator::BakeOptions o;
  try {
    o = generator::apply_profile(o, profile, atmosphere);
  } catch (const scene_profiles::ProfileError& e) {
    throw InputError(e.what());
  }
  if (c.samples) o.scattering_samples = *c.samples;
  if (c.transmittance_samples) o.transmittance_samples = *c.transmittance_samples;
  if (c.max_sun_zenith_deg) {
    o.max_sun_zenith_deg = *c.max_sun_zenith_deg;  // still validated, as before
    err << "bake: warning: --max-sun-zenith has no effect since table mapping 2 (docs/lut_format.md): "
           "every altitude's sun axis runs from its own horizon to the zenith\n";
  }
  if (const auto z = lut_formats::parse_compression(c.compression)) o.compression = *z;
  if (c.no_compression) o.compression = lut_formats::Compression::none;
  o.device = c.device;
  if (const auto m = generator::parse_multiple_scattering(c.multiple_scattering)) {
    o.multiple_scattering = *m;
  } else {
    throw InputError("--multiple-scattering " + c.multiple_scattering + ": not a method; allowed: orders, approx, none");
  }
  if (o.multiple_scattering != generator::MultipleScattering::none && o.scattering)
    for (const auto& [flag, given] : {std::pair{"--max-error", c.max_error_pct.has_value()},
                                      std::pair{"--error-budget", c.error_budget_pct.has_value()}})
      if (given)
        throw InputError(std::string(flag) + ": the bake verifies the radiance against single scattering, so "
                         "it would bound the single-scattering components only, not the multiple scattering "
                         "(--multiple-scattering " + c.multiple_scattering +
                         ") that the sky adds; its error against the full sky: skylut bench --multiple-scattering");
  if (c.max_orders) {
    if (o.multiple_scattering != generator::MultipleScattering::orders)
      throw InputError("--max-orders needs --multiple-scattering orders");
    o.multiple_scattering_max_orders = *c.max_orders;
  }
  if (c.orders_tolerance_pct) {
    if (o.multiple_scattering != generator::MultipleScattering::orders)
      throw InputError("--orders-tolerance needs --multiple-scattering orders");
    const double pct = *c.orders_tolerance_pct;
    if (!(pct >= 1e-7 && pct <= 10.0)) {
      char msg[160];
      std::snprintf(msg, sizeof msg, "--orders-tolerance %g: allowed 1e-7 to 10 (per cent)", pct);
      throw InputError(msg);
    }
    o.multiple_scattering_tolerance = pct / 100.0;
  }
  try {
    generator::validate_bake_options(o);
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }

  std::optional<generator::ErrorBudgetChoice> budget;
  if (c.error_budget_pct) {
    budget = choose_budget_sizes(atmosphere, o, directory, *c.error_budget_pct, c.quiet, err);
    o = budget->chosen;
    if (!directory.max_error_pct) directory.max_error_pct = c.error_budget_pct;  // the same figure, checked again
  }

  ProgressReporter reporter(err, "bake: ", !c.quiet);
  generator::BakeTiming t;
  try {
    t = generator::bake_to_directory(atmosphere, o, c.out_dir, bake_progress(reporter, o), directory);
  } catch (const std::invalid_argument& e) {  // the memory estimate, refused before any work
    throw InputError(e.what());
  } catch (const generator::VerificationFailed& e) {
    reporter.finish();
    throw AccuracyError(c.out_dir.string() + ": " + e.what());
  }
  reporter.finish();
  for (const auto& w : t.warnings) err << "skylut: warning: " << w << '\n';  // even with -q
  if (!c.quiet) {
    char line[256];
    if (const auto& v = t.verification) {
      const bool radiance = v->radiance.has_value();
      const lut_formats::VerifiedError& e = radiance ? *v->radiance : *v->transmittance;
      std::snprintf(line, sizeof line,
                    "bake: verified %llu geometries in %.2f s: %s error median %.3g %%, p99 %.3g %%, max %.3g %%\n",
                    static_cast<unsigned long long>(v->samples), v->seconds, radiance ? "radiance" : "transmittance",
                    100.0 * e.median, 100.0 * e.p99, 100.0 * e.max);
      err << line;
    }
    std::snprintf(line, sizeof line,
                  "bake: wrote %s on %s (build %.2f s, kernels %.3f + %.3f + %.3f s, wall %.2f s)\n",
                  c.out_dir.string().c_str(), t.device.c_str(), t.build_s,
                  t.transmittance_kernel_s, t.multiple_scattering_kernel_s, t.scattering_kernel_s, t.wall_s);
    err << line;
  }
  if (c.json) {
    nlohmann::ordered_json j;
    j["out"] = c.out_dir.string();
    j["device"] = t.device;
    j["build_s"] = t.build_s;
    j["transmittance_kernel_s"] = t.transmittance_kernel_s;
    j["scattering_kernel_s"] = t.scattering_kernel_s;
    j["multiple_scattering"] = generator::to_string(o.multiple_scattering);
    j["multiple_scattering_kernel_s"] = t.multiple_scattering_kernel_s;
    if (o.multiple_scattering == generator::MultipleScattering::orders) {
      j["multiple_scattering_orders"] = t.multiple_scattering_orders;
      j["multiple_scattering_order_share"] = t.multiple_scattering_order_share;
      j["multiple_scattering_tail_change"] = t.multiple_scattering_tail_change;
    }
    j["bake_kernel_s"] = t.transmittance_kernel_s + t.multiple_scattering_kernel_s + t.scattering_kernel_s;
    j["wall_s"] = t.wall_s;
    j["warnings"] = t.warnings;
    // The manifest's own record (docs/lut_format.md "verification"), so that both agree.
    if (t.verification) {
      std::ifstream in(c.out_dir / lut_formats::kManifestFile);
      const auto manifest = nlohmann::ordered_json::parse(in);
      j["verification"] = manifest.at("verification");
      j["verification_s"] = t.verification->seconds;
    }
    if (budget) j["error_budget"] = budget_json(*c.error_budget_pct, *budget);
    j["profile"] = nlohmann::ordered_json::parse(o.profile_json);
    out << j.dump() << '\n';
  }
}

void run_profiles(std::ostream& out) {
  for (const auto& name : scene_profiles::builtin_profile_names())
    out << name << "\t" << scene_profiles::builtin_profile(name).description << '\n';
}

void run_profile(const std::string& name, std::ostream& out) {
  try {
    out << nlohmann::ordered_json::parse(scene_profiles::profile_to_json(scene_profiles::load_profile(name))).dump(2) << '\n';
  } catch (const scene_profiles::ProfileError& e) {
    throw InputError(e.what());
  }
}

void run_list_devices(std::ostream& out) {
  const auto devices = generator::list_opencl_devices();
  if (devices.empty()) throw generator::GeneratorError("no OpenCL device found (try `clinfo -l`)");
  for (const auto& d : devices) out << d << '\n';
}

void run_info(const std::filesystem::path& path, bool json, std::ostream& out) {
  out << (json ? lut_formats::describe_json(path) : lut_formats::describe_text(path));
}

void run_check(const std::filesystem::path& dir, std::ostream& out) {
  lut_formats::check_directory(dir);
  const auto m = lut_formats::read_manifest(dir);
  out << dir.string() << ": valid (" << m.tables.size() << (m.tables.size() == 1 ? " table" : " tables")
      << ")\n";
  // What the bake warned about (the manifest's `warnings`): valid tables, but worth knowing.
  for (const auto& w : m.warnings) out << "warning: bake: " << w << "\n";
  // Left by a bake or a write that died: not part of the tables, so not a failure.
  for (const auto& stale : lut_formats::stale_temporaries(dir))
    out << "warning: " << stale.string()
        << ": stale temporary of a dead bake (its process is gone); the next bake of this directory removes it\n";
}

}  // namespace skylut::cli
