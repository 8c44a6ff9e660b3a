// `skylut bake`, `skylut info`, `skylut check`: thin wrappers over the generator and
// lut_formats libraries (option parsing of sizes and table lists lives here).
#include <cstdio>
#include <ostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "skylut/cli_commands.hpp"
#include "skylut/generator.hpp"

namespace skylut::cli {
namespace {

// "256x64" -> {256, 64}; the count of numbers must be `n`.
std::vector<int> parse_size(const std::string& flag, const std::string& text, std::size_t n,
                            const char* shape) {
  std::vector<int> out;
  if (text.empty() || text.back() == 'x' || text.front() == 'x')
    throw InputError(flag + " = '" + text + "'; expected " + shape);
  std::stringstream in(text);
  std::string part;
  while (std::getline(in, part, 'x')) {
    try {
      std::size_t used = 0;
      const int v = std::stoi(part, &used);
      if (used != part.size()) throw std::invalid_argument(part);
      out.push_back(v);
    } catch (const std::exception&) {
      throw InputError(flag + " = '" + text + "': '" + part + "' is not an integer; expected " + shape);
    }
  }
  if (out.size() != n) throw InputError(flag + " = '" + text + "'; expected " + shape);
  return out;
}

}  // namespace

void run_bake(const BakeCommand& c, std::ostream& out, std::ostream& err) {
  if (c.out_dir.empty()) throw InputError("--out DIR is required");
  const Atmosphere atmosphere = load_atmosphere(c.atmosphere);
  BakeOptions o;
  o.transmittance = o.scattering = false;
  std::stringstream list(c.tables);
  for (std::string t; std::getline(list, t, ',');) {
    if (t == "transmittance") o.transmittance = true;
    else if (t == "scattering") o.scattering = true;
    else throw InputError("--tables: unknown table '" + t + "'; allowed: transmittance, scattering");
  }
  if (!c.size_transmittance.empty()) {
    const auto v = parse_size("--size-transmittance", c.size_transmittance, 2, "MUxR, e.g. 256x64");
    o.transmittance_size_mu = v[0];
    o.transmittance_size_r = v[1];
  }
  if (!c.size_scattering.empty()) {
    const auto v = parse_size("--size-scattering", c.size_scattering, 4, "RxMUxMU_SxNU, e.g. 32x128x32x8");
    o.scattering_size_r = v[0];
    o.scattering_size_mu = v[1];
    o.scattering_size_mu_s = v[2];
    o.scattering_size_nu = v[3];
  }
  if (c.samples) o.scattering_samples = *c.samples;
  if (c.transmittance_samples) o.transmittance_samples = *c.transmittance_samples;
  if (c.max_sun_zenith_deg) {
    o.max_sun_zenith_deg = *c.max_sun_zenith_deg;  // still validated, as before
    err << "bake: warning: --max-sun-zenith has no effect since table mapping 2 (docs/lut_format.md): "
           "every altitude's sun axis runs from its own horizon to the zenith\n";
  }
  if (c.half) o.scattering_precision = lut::Precision::float16;
  if (c.no_compression) o.compression = lut::Compression::none;
  o.device = c.device;
  try {
    validate_bake_options(o);
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }

  BakeProgress progress;
  if (!c.quiet) {
    progress = [&err](const std::string& stage, double fraction) {
      char line[96];
      std::snprintf(line, sizeof line, "bake: %s %3.0f %%\n", stage.c_str(), 100.0 * fraction);
      err << line << std::flush;
    };
  }
  const BakeTiming t = bake_to_directory(atmosphere, o, c.out_dir, progress);
  for (const auto& w : t.warnings) err << "skylut: warning: " << w << '\n';  // even with -q
  if (!c.quiet) {
    char line[256];
    std::snprintf(line, sizeof line,
                  "bake: wrote %s on %s (build %.2f s, kernels %.3f + %.3f s, wall %.2f s)\n",
                  c.out_dir.string().c_str(), t.device.c_str(), t.build_s,
                  t.transmittance_kernel_s, t.scattering_kernel_s, t.wall_s);
    err << line;
  }
  if (c.json) {
    nlohmann::ordered_json j;
    j["out"] = c.out_dir.string();
    j["device"] = t.device;
    j["build_s"] = t.build_s;
    j["transmittance_kernel_s"] = t.transmittance_kernel_s;
    j["scattering_kernel_s"] = t.scattering_kernel_s;
    j["bake_kernel_s"] = t.transmittance_kernel_s + t.scattering_kernel_s;
    j["wall_s"] = t.wall_s;
    j["warnings"] = t.warnings;
    out << j.dump() << '\n';
  }
}

void run_list_devices(std::ostream& out) {
  const auto devices = list_opencl_devices();
  if (devices.empty()) throw GeneratorError("no OpenCL device found (try `clinfo -l`)");
  for (const auto& d : devices) out << d << '\n';
}

void run_info(const std::filesystem::path& path, bool json, std::ostream& out) {
  out << (json ? lut::describe_json(path) : lut::describe_text(path));
}

void run_check(const std::filesystem::path& dir, std::ostream& out) {
  lut::check_directory(dir);
  const auto m = lut::read_manifest(dir);
  out << dir.string() << ": valid (" << m.tables.size() << (m.tables.size() == 1 ? " table" : " tables")
      << ")\n";
}

}  // namespace skylut::cli
