// Writes the seed tables of fuzz/corpus/exr_table/ (docs/testing.md "Fuzzing"): tiny valid
// tables of both kinds, every precision and compression the format allows, and damaged copies
// (truncated, a wrong content hash), a few hundred bytes to a few KiB each. Run by hand to
// regenerate them: build/tests/stress/skylut_make_exr_corpus fuzz/corpus/exr_table
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "skylut/atmosphere/atmosphere.hpp"
#include "skylut/lut_formats/lut_file.hpp"

namespace {
using namespace skylut;
using namespace skylut::lut_formats;

// The earth's numbers without its long description: the header stays small.
atmosphere::Atmosphere small_atmosphere() {
  atmosphere::Atmosphere a = atmosphere::preset_atmosphere("earth");
  a.name = "seed";
  a.description.clear();
  return a;
}

Table table(TableKind kind, Precision precision) {
  const atmosphere::Atmosphere a = small_atmosphere();
  Table t;
  t.meta.kind = kind;
  t.meta.size_r = 2;
  t.meta.size_mu = 4;
  if (kind == TableKind::scattering) {
    t.meta.size_mu_s = 2;
    t.meta.size_nu = 2;
    t.meta.mu_s_min = -std::sqrt(a.top_radius_m * a.top_radius_m - a.bottom_radius_m * a.bottom_radius_m) / a.top_radius_m;
  }
  t.meta.bottom_radius_m = a.bottom_radius_m;
  t.meta.top_radius_m = a.top_radius_m;
  t.meta.atmosphere_json = atmosphere::atmosphere_to_json(a);
  t.meta.generator_version = "0.1.0";
  t.meta.quadrature = "gauss-legendre-8-geometric";
  t.meta.samples = 8;
  t.meta.precision = precision;
  const std::size_t n = std::size_t(t.meta.width()) * t.meta.height() * t.channels();
  for (std::size_t i = 0; i < n; ++i)
    t.pixels.push_back(kind == TableKind::transmittance ? 0.125f * float(i % 17) : -10.0f + 0.25f * float(i % 13));
  return t;
}

std::vector<char> bytes_of(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void put(const std::filesystem::path& p, const std::vector<char>& bytes) {
  std::ofstream(p, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
}
}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s DIR\n", argv[0]);
    return 2;
  }
  const std::filesystem::path dir = argv[1];
  std::filesystem::create_directories(dir);
  write_table(dir / "transmittance_zip.exr", table(TableKind::transmittance, Precision::float32));
  write_table(dir / "transmittance_none.exr", table(TableKind::transmittance, Precision::float32),
              {Compression::none});
  write_table(dir / "scattering_float_zip.exr", table(TableKind::scattering, Precision::float32));
  write_table(dir / "scattering_float_none.exr", table(TableKind::scattering, Precision::float32),
              {Compression::none});
  write_table(dir / "scattering_half_zip.exr", table(TableKind::scattering, Precision::float16));
  // A scene profile's table (mapping 3): one fixed altitude and sun, Rayleigh only.
  Table fixed = table(TableKind::scattering, Precision::float32);
  fixed.meta.size_r = 1;
  fixed.meta.size_mu_s = 1;
  fixed.meta.altitude_min_m = fixed.meta.altitude_max_m = 0.0;
  fixed.meta.sun_zenith_min_deg = fixed.meta.sun_zenith_max_deg = 30.0;
  fixed.meta.mie = false;
  fixed.meta.profile_json = "{\"name\":\"seed\",\"altitude_m\":0.0,\"sun_zenith_deg\":30.0}";
  fixed.pixels.assign(std::size_t(fixed.meta.width()) * fixed.meta.height() * fixed.channels(), -7.5f);
  write_table(dir / "scattering_fixed_rayleigh.exr", fixed);
  // Damaged copies: cut in the pixel data and in the header; one pixel changed (hash mismatch).
  const std::vector<char> zip = bytes_of(dir / "transmittance_zip.exr");
  put(dir / "truncated_pixels.exr", std::vector<char>(zip.begin(), zip.begin() + std::ptrdiff_t(zip.size() * 9 / 10)));
  put(dir / "truncated_header.exr", std::vector<char>(zip.begin(), zip.begin() + std::ptrdiff_t(zip.size() / 3)));
  std::vector<char> raw = bytes_of(dir / "transmittance_none.exr");
  raw[raw.size() - 3] ^= 0x40;
  put(dir / "wrong_hash.exr", raw);
  for (const auto& e : std::filesystem::directory_iterator(dir))
    std::printf("%s %ju bytes\n", e.path().filename().c_str(), std::uintmax_t(e.file_size()));
  return 0;
}
