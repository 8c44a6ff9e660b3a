// The configurations of `skylut bench`: the default tables, each table axis halved and
// doubled, the scattering table scaled on all four axes together (texels x1/8 ... x4), the
// quadrature nodes, half floats, and the ray-march from 8 x 4 to 512 x 64 steps.
#include <algorithm>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "skylut/bench/bench_suite.hpp"
#include "skylut/render/raymarch_limits.hpp"

namespace skylut::bench {
namespace {

std::string size_t_label(const generator::BakeOptions& b) {
  return std::to_string(b.transmittance_size_mu) + "x" + std::to_string(b.transmittance_size_r);
}
std::string size_s_label(const generator::BakeOptions& b) {
  return std::to_string(b.scattering_size_r) + "x" + std::to_string(b.scattering_size_mu) + "x" +
         std::to_string(b.scattering_size_mu_s) + "x" + std::to_string(b.scattering_size_nu);
}

// "T 512x128/64, S 40x112x40x10/16, float": sizes / quadrature nodes per ray, precision.
std::string table_label(const generator::BakeOptions& b) {
  return "T " + size_t_label(b) + "/" + std::to_string(b.transmittance_samples) + ", S " + size_s_label(b) + "/" +
         std::to_string(b.scattering_samples) + ", " + (b.scattering_precision == lut_formats::Precision::float16 ? "half" : "float");
}

std::vector<Config> make_configs() {
  std::vector<Config> out;
  const generator::BakeOptions d{};
  auto table = [&](std::string id, const char* family, bool quick, auto&& edit, double factor = 1.0) {
    Config c;
    c.id = std::move(id);
    c.family = family;
    c.tables = true;
    c.bake = d;
    edit(c.bake);
    c.label = table_label(c.bake);
    c.texel_factor = factor;
    c.quick = quick;
    out.push_back(std::move(c));
  };
  table("default", kFamilyDefault, true, [](generator::BakeOptions&) {});
  // One axis at a time, halved and doubled.
  table("t-mu-256", kFamilyTransmittance, false, [](generator::BakeOptions& b) { b.transmittance_size_mu = 256; });
  table("t-mu-1024", kFamilyTransmittance, false, [](generator::BakeOptions& b) { b.transmittance_size_mu = 1024; });
  table("t-r-64", kFamilyTransmittance, false, [](generator::BakeOptions& b) { b.transmittance_size_r = 64; });
  table("t-r-256", kFamilyTransmittance, false, [](generator::BakeOptions& b) { b.transmittance_size_r = 256; });
  table("s-r-20", kFamilyScatteringAxis, false, [](generator::BakeOptions& b) { b.scattering_size_r = 20; });
  table("s-r-80", kFamilyScatteringAxis, false, [](generator::BakeOptions& b) { b.scattering_size_r = 80; });
  table("s-mu-56", kFamilyScatteringAxis, false, [](generator::BakeOptions& b) { b.scattering_size_mu = 56; });
  table("s-mu-224", kFamilyScatteringAxis, false, [](generator::BakeOptions& b) { b.scattering_size_mu = 224; });
  table("s-mu_s-20", kFamilyScatteringAxis, false, [](generator::BakeOptions& b) { b.scattering_size_mu_s = 20; });
  table("s-mu_s-80", kFamilyScatteringAxis, false, [](generator::BakeOptions& b) { b.scattering_size_mu_s = 80; });
  // The view-sun axis spans its range with size_nu - 1 intervals: 9 -> 5 (rounded up) and 18.
  table("s-nu-6", kFamilyScatteringAxis, false, [](generator::BakeOptions& b) { b.scattering_size_nu = 6; });
  table("s-nu-19", kFamilyScatteringAxis, false, [](generator::BakeOptions& b) { b.scattering_size_nu = 19; });
  // All four scattering axes by the same factor f^(1/4) (mu even, nu by its intervals).
  struct Scale {
    const char* id;
    double factor;
    int r, mu, mu_s, nu;
    bool quick;
  };
  // Of the default 40 x 112 x 40 x 10 (9 intervals): f^(1/4) = 0.595, 0.707, 0.841, 1.189, 1.414.
  for (const Scale& s : {Scale{"s-x0.125", 0.125, 24, 66, 24, 6, false}, Scale{"s-x0.25", 0.25, 28, 80, 28, 7, true},
                         Scale{"s-x0.5", 0.5, 34, 94, 34, 9, false}, Scale{"s-x2", 2.0, 48, 134, 48, 12, false},
                         Scale{"s-x4", 4.0, 57, 158, 57, 14, true}})
    table(
        s.id, kFamilyScatteringScale, s.quick,
        [&s](generator::BakeOptions& b) {
          b.scattering_size_r = s.r;
          b.scattering_size_mu = s.mu;
          b.scattering_size_mu_s = s.mu_s;
          b.scattering_size_nu = s.nu;
        },
        s.factor);
  // The earlier default, 0.74x the texels: what the larger view and altitude axes buy.
  table(
      "s-32x80x40x13", kFamilyScatteringScale, false,
      [](generator::BakeOptions& b) {
        b.scattering_size_r = 32;
        b.scattering_size_mu = 80;
        b.scattering_size_mu_s = 40;
        b.scattering_size_nu = 13;
      },
      32.0 * 80 * 40 * 13 / (40.0 * 112 * 40 * 10));
  for (int n : {8, 32, 64})
    table("samples-" + std::to_string(n), kFamilySamples, n != 64, [n](generator::BakeOptions& b) { b.scattering_samples = n; });
  for (int n : {32, 128})
    table("t-samples-" + std::to_string(n), kFamilyTransmittanceSamples, false,
          [n](generator::BakeOptions& b) { b.transmittance_samples = n; });
  table("half", kFamilyPrecision, true, [](generator::BakeOptions& b) { b.scattering_precision = lut_formats::Precision::float16; });
  // Twice the texels in half floats: the default's bytes.
  table("half-s-x2", kFamilyPrecision, false, [](generator::BakeOptions& b) {
    b.scattering_precision = lut_formats::Precision::float16;
    b.scattering_size_r = 48;
    b.scattering_size_mu = 134;
    b.scattering_size_mu_s = 48;
    b.scattering_size_nu = 12;
  });
  // The ray-march: Smutny 2021's 16 x 8 and coarser/finer settings up to one converged on the set.
  struct Steps {
    int view, light;
    bool quick;
  };
  for (const Steps& s : {Steps{8, 4, false}, Steps{16, 8, true}, Steps{32, 8, false}, Steps{32, 16, true},
                         Steps{64, 16, false}, Steps{64, 32, false}, Steps{128, 32, true}, Steps{256, 64, true},
                         Steps{512, 64, false}}) {
    Config c;
    c.id = "rm-" + std::to_string(s.view) + "x" + std::to_string(s.light);
    c.family = kFamilyRaymarch;
    c.tables = false;
    c.manual = false;
    c.view_steps = s.view;
    c.light_steps = s.light;
    c.label = "ray-march " + std::to_string(s.view) + " x " + std::to_string(s.light) +
              (s.view == 16 && s.light == 8 ? " (Smutny 2021)" : "");
    c.quick = s.quick;
    out.push_back(std::move(c));
  }
  return out;
}

}  // namespace

const std::vector<Config>& all_configs() {
  static const std::vector<Config> configs = make_configs();
  return configs;
}

std::vector<Config> quick_configs() {
  std::vector<Config> out;
  for (const Config& c : all_configs())
    if (c.quick) {
      out.push_back(c);
      out.back().manual = c.tables && c.id == "default";  // quick: manual filtering once
    }
  return out;
}

std::vector<Config> select_configs(const std::string& ids) {
  std::vector<std::string> wanted;
  std::stringstream in(ids);
  for (std::string id; std::getline(in, id, ',');) {
    while (!id.empty() && id.front() == ' ') id.erase(id.begin());
    while (!id.empty() && id.back() == ' ') id.pop_back();
    if (id.empty()) continue;
    const bool known = std::any_of(all_configs().begin(), all_configs().end(),
                                   [&](const Config& c) { return c.id == id; });
    int view = 0, light = 0;
    char end = 0;
    if (!known && std::sscanf(id.c_str(), "rm-%dx%d%c", &view, &light, &end) == 2)
      if (const std::string why = render::raymarch_steps_problem(view, light); !why.empty())
        throw std::invalid_argument("--configs: '" + id + "' is not offered: " + why);
    if (!known) {
      std::string list;
      for (const Config& c : all_configs()) list += (list.empty() ? "" : ", ") + c.id;
      throw std::invalid_argument("--configs: unknown configuration '" + id + "'; known: " + list);
    }
    wanted.push_back(id);
  }
  if (wanted.empty()) throw std::invalid_argument("--configs = '" + ids + "' names no configuration; known: see --list");
  std::vector<Config> out;
  for (const Config& c : all_configs())
    if (std::find(wanted.begin(), wanted.end(), c.id) != wanted.end()) out.push_back(c);
  return out;
}

}  // namespace skylut::bench
