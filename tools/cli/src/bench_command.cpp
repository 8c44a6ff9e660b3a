// `skylut bench`: the sweep of skylut::bench (bench/) as a command. Every option is
// validated before any device is opened; every output file appears together with the others
// or not at all (docs/cli.md "skylut bench").
#include <cstdio>
#include <fstream>
#include <optional>
#include <ostream>
#include <sstream>

#include "skylut/bench/bench_suite.hpp"
#include "skylut/bench/multiple_scattering_bench.hpp"
#include "skylut/bench/profile_bench.hpp"
#include "frames_bench_command.hpp"
#include "option_range.hpp"
#include "skylut/cli/cli_commands.hpp"
#include "skylut/render/image_output.hpp"
#include "skylut/cli/progress_reporter.hpp"
#include "skylut/vulkan/vulkan_compute.hpp"

namespace skylut::cli {
namespace {

namespace fs = std::filesystem;

constexpr int kMaxRepetitions = 100;
constexpr int kMaxBakeRuns = 10;

std::string quoted(const std::string& s) { return "'" + s + "'"; }

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// An output directory: an existing directory, or one that can be created (with its parents).
void check_directory(const char* option, const fs::path& dir) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw InputError(std::string(option) + " = " + quoted(dir.string()) + " exists and is not a directory");
}
void create_directory(const char* option, const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec)
    throw InputError(std::string(option) + " = " + quoted(dir.string()) + ": cannot create the directory: " +
                     ec.message());
}

// `to` as a link from a document in `from_dir`.
std::string link(const fs::path& to, const fs::path& from_dir) {
  const fs::path rel = fs::absolute(to).lexically_normal().lexically_relative(fs::absolute(from_dir).lexically_normal());
  return rel.empty() ? to.string() : rel.generic_string();
}

std::string shell_word(const std::string& s) {
  if (!s.empty() && s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-./,=:+") ==
                        std::string::npos)
    return s;
  std::string q = "'";
  for (char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

// `skylut bench --profiles`: the scene-profile benchmark (bench/profile_bench.hpp).
void run_profiles_bench(const BenchOptions& o, const atmosphere::Atmosphere& atmosphere, int repetitions, int bake_runs,
                        std::ostream& out, std::ostream& err) {
  if (o.out_dir.empty()) throw InputError("--out DIR is required (where profiles.json and profiles.csv go)");
  std::string docs_text;
  if (!o.docs.empty()) {
    std::error_code ec;
    if (!fs::is_regular_file(o.docs, ec))
      throw InputError("--docs = " + quoted(o.docs.string()) + " is not an existing file");
    docs_text = read_text(o.docs);
    try {
      (void)bench::replace_profiles_section(docs_text, "");
    } catch (const std::invalid_argument& e) {
      throw InputError("--docs = " + quoted(o.docs.string()) + " " + e.what());
    }
  }
  check_directory("--out", o.out_dir);
  create_directory("--out", o.out_dir);
  bench::SweepOptions so;
  so.repetitions = repetitions;
  so.bake_runs = bake_runs;
  so.opencl_device = o.device;
  so.tolerance = o.tolerance;
  so.threads = o.threads;
  ProgressReporter reporter(err, "bench: ", !o.quiet);
  // The benchmark's own lines: each a finished step (its reference progress already comes
  // every tenth, bench/src/sweep.cpp).
  if (!o.quiet) so.progress = [&reporter](const std::string& line) { reporter.line(line); };
  bench::ProfileBench b;
  try {
    b = bench::run_profile_bench(atmosphere, so);
  } catch (const vulkan::VulkanUnavailable& e) {
    throw std::runtime_error(std::string("no Vulkan device: ") + e.what());
  }
  render::StagedFiles staged;
  auto write = [&](const fs::path& path, const std::string& text) {
    std::ofstream f(staged.stage(path), std::ios::binary);
    f << text;
    if (!f.flush()) throw InputError(path.string() + ": cannot write the file");
  };
  const std::string json = bench::profiles_json(b);
  write(o.out_dir / "profiles.json", json);
  write(o.out_dir / "profiles.csv", bench::profiles_csv(b));
  write(o.out_dir / "profiles_section.md", bench::profiles_markdown(b));
  if (!o.docs.empty()) write(o.docs, bench::replace_profiles_section(read_text(o.docs), bench::profiles_markdown(b)));
  staged.commit();
  if (o.json) out << json;
  else out << "results: " << (o.out_dir / "profiles.json").string() << '\n';
}

// `skylut bench --multiple-scattering` (bench/multiple_scattering_bench.hpp).
void run_multiple_scattering_bench(const BenchOptions& o, const atmosphere::Atmosphere& atmosphere, int bake_runs,
                                   std::ostream& out, std::ostream& err) {
  require_in("--paths", o.paths, 256L, 16777216L);
  if (!o.docs.empty()) {
    std::error_code ec;
    if (!fs::is_regular_file(o.docs, ec))
      throw InputError("--docs = " + quoted(o.docs.string()) + " is not an existing file");
    try {
      (void)bench::replace_multiple_scattering_section(read_text(o.docs), "");
    } catch (const std::invalid_argument& e) {
      throw InputError("--docs = " + quoted(o.docs.string()) + " " + e.what());
    }
  }
  check_directory("--out", o.out_dir);
  create_directory("--out", o.out_dir);
  bench::SweepOptions so;
  so.bake_runs = bake_runs;
  so.opencl_device = o.device;
  ProgressReporter reporter(err, "bench: ", !o.quiet);
  if (!o.quiet) so.progress = [&reporter](const std::string& line) { reporter.line(line); };
  const bench::MultipleScatteringBench b = bench::run_multiple_scattering_bench(atmosphere, so, o.paths);
  render::StagedFiles staged;
  auto write = [&](const fs::path& path, const std::string& text) {
    std::ofstream f(staged.stage(path), std::ios::binary);
    f << text;
    if (!f.flush()) throw InputError(path.string() + ": cannot write the file");
  };
  const std::string json = bench::multiple_scattering_json(b);
  write(o.out_dir / "multiple_scattering.json", json);
  write(o.out_dir / "multiple_scattering_section.md", bench::multiple_scattering_markdown(b));
  if (!o.docs.empty())
    write(o.docs, bench::replace_multiple_scattering_section(read_text(o.docs), bench::multiple_scattering_markdown(b)));
  staged.commit();
  if (o.json) out << json;
  else out << "results: " << (o.out_dir / "multiple_scattering.json").string() << '\n';
}

}  // namespace

void run_bench(const BenchOptions& o, std::ostream& out, std::ostream& err) {
  // --- validation: nothing is opened or written before every option passed ------------------
  std::vector<bench::Config> configs;
  try {
    configs = o.configs.empty() ? (o.quick ? bench::quick_configs() : bench::all_configs())
                                : bench::select_configs(o.configs);
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }
  if (o.list) {
    for (const bench::Config& c : configs) {
      char line[256];
      std::snprintf(line, sizeof line, "%-18s %-22s %s%s\n", c.id.c_str(), c.family.c_str(), c.label.c_str(),
                    c.quick ? "  [quick]" : "");
      out << line;
    }
    return;
  }
  AtmosphereSource source = o.atmosphere;
  if (source.preset.empty() && source.file.empty()) source.preset = "earth";
  const atmosphere::Atmosphere atmosphere = load_atmosphere(source);
  const int repetitions = o.repetitions.value_or(o.quick ? 3 : 9);
  require_in("--repetitions", repetitions, 1, kMaxRepetitions);
  const int bake_runs = o.bake_runs.value_or(o.quick ? 1 : 3);
  require_in("--bake-runs", bake_runs, 1, kMaxBakeRuns);
  require_in("--tolerance", o.tolerance, kMinTolerance, kMaxTolerance);
  if (o.out_dir.empty()) throw InputError("--out DIR is required (where results.json, results.csv and the plots go)");
  if (o.frames) {
    run_frames_bench(o, atmosphere, out, err);
    return;
  }
  if (o.profiles) {
    run_profiles_bench(o, atmosphere, repetitions, bake_runs, out, err);
    return;
  }
  if (o.multiple_scattering) {
    run_multiple_scattering_bench(o, atmosphere, bake_runs, out, err);
    return;
  }
  std::string docs_text;
  if (!o.docs.empty()) {
    std::error_code ec;
    if (!fs::is_regular_file(o.docs, ec))
      throw InputError("--docs = " + quoted(o.docs.string()) + " is not an existing file (the Markdown document whose "
                       "generated section is rewritten, e.g. docs/benchmarks.md)");
    std::ifstream probe(o.docs);
    if (!probe) throw InputError("--docs = " + quoted(o.docs.string()) + " cannot be read");
    docs_text = read_text(o.docs);
    try {
      (void)bench::replace_generated_section(docs_text, "");
    } catch (const std::invalid_argument& e) {
      throw InputError("--docs = " + quoted(o.docs.string()) + " " + e.what());
    }
  }
  const fs::path plot_dir = o.plot_dir.empty() ? o.out_dir : o.plot_dir;
  check_directory("--out", o.out_dir);
  check_directory("--plot-dir", plot_dir);
  create_directory("--out", o.out_dir);
  create_directory("--plot-dir", plot_dir);

  // The command as given, in canonical form (for the reports).
  std::string command = "skylut bench";
  if (!o.atmosphere.preset.empty()) command += " --preset " + shell_word(o.atmosphere.preset);
  if (!o.atmosphere.file.empty()) command += " --atmosphere " + shell_word(o.atmosphere.file.string());
  if (o.quick) command += " --quick";
  if (!o.configs.empty()) command += " --configs " + shell_word(o.configs);
  if (o.repetitions) command += " --repetitions " + std::to_string(*o.repetitions);
  if (o.bake_runs) command += " --bake-runs " + std::to_string(*o.bake_runs);
  if (o.tolerance != 1e-8) {
    std::ostringstream t;
    t << o.tolerance;
    command += " --tolerance " + t.str();
  }
  command += " --out " + shell_word(o.out_dir.string());
  if (!o.plot_dir.empty()) command += " --plot-dir " + shell_word(o.plot_dir.string());
  if (!o.docs.empty()) command += " --docs " + shell_word(o.docs.string());

  // --- the sweep ------------------------------------------------------------------------------
  bench::SweepOptions so;
  so.configs = configs;
  so.repetitions = repetitions;
  so.bake_runs = bake_runs;
  so.opencl_device = o.device;
  so.tolerance = o.tolerance;
  so.threads = o.threads;
  if (!o.no_cache) so.cache_dir = o.out_dir;
  ProgressReporter reporter(err, "bench: ", !o.quiet);
  // The sweep's own lines: each a finished step (its reference progress already comes every
  // tenth, bench/src/sweep.cpp).
  if (!o.quiet) so.progress = [&reporter](const std::string& line) { reporter.line(line); };
  reporter.line(std::to_string(configs.size()) + " configurations" + (o.quick ? " (--quick)" : "") + ", " +
                std::to_string(repetitions) + " timed dispatches each, " + std::to_string(bake_runs) +
                " bake(s) per table");
  bench::Sweep sweep;
  try {
    sweep = bench::run_sweep(atmosphere, so);
  } catch (const vulkan::VulkanUnavailable& e) {
    throw std::runtime_error(std::string("no Vulkan device: ") + e.what() +
                             " (lavapipe: install mesa-vulkan-drivers; VK_DRIVER_FILES selects a driver)");
  }
  sweep.info.quick = o.quick;
  sweep.info.selection = !o.configs.empty();
  sweep.info.command = command;
  const bench::Analysis analysis = bench::analyse(sweep.results);

  // --- the files, all together ----------------------------------------------------------------
  const fs::path results_json = o.out_dir / "results.json", results_csv = o.out_dir / "results.csv",
                 summary_json = o.out_dir / "summary.json", section_md = o.out_dir / "benchmarks_section.md",
                 pareto_svg = plot_dir / "bench_pareto.svg", sizes_svg = plot_dir / "bench_table_sizes.svg";
  std::vector<fs::path> files = {results_json, results_csv, summary_json, section_md, pareto_svg, sizes_svg};
  if (!o.docs.empty()) files.push_back(o.docs);
  auto links_from = [&](const fs::path& dir) {
    bench::ReportLinks l;
    l.pareto_svg = link(pareto_svg, dir);
    l.sizes_svg = link(sizes_svg, dir);
    l.results_json = link(results_json, dir);
    l.results_csv = link(results_csv, dir);
    l.summary_json = link(summary_json, dir);
    return l;
  };
  const std::string summary = bench::summary_json(sweep.info, sweep.results, analysis, files);
  render::StagedFiles staged;
  auto write = [&](const fs::path& path, const std::string& text) {
    std::ofstream f(staged.stage(path), std::ios::binary);
    f << text;
    if (!f.flush()) throw InputError(path.string() + ": cannot write the file");
  };
  write(results_json, bench::results_json(sweep.results, analysis));
  write(results_csv, bench::results_csv(sweep.results, analysis));
  write(summary_json, summary);
  write(section_md, bench::markdown_section(sweep.info, sweep.results, analysis, links_from(o.out_dir)));
  write(pareto_svg, bench::pareto_svg(sweep.results, analysis, sweep.info));
  write(sizes_svg, bench::table_sizes_svg(sweep.results, analysis, sweep.info));
  if (!o.docs.empty()) {
    const fs::path docs_dir = o.docs.parent_path().empty() ? fs::path(".") : o.docs.parent_path();
    // Read again: the document may have been edited while the sweep ran.
    docs_text = read_text(o.docs);
    std::string rewritten;
    try {
      rewritten = bench::replace_generated_section(
          docs_text, bench::markdown_section(sweep.info, sweep.results, analysis, links_from(docs_dir)));
    } catch (const std::invalid_argument& e) {
      throw InputError("--docs = " + quoted(o.docs.string()) + " " + e.what() + " (changed during the run)");
    }
    write(o.docs, rewritten);
  }
  staged.commit();
  if (!o.quiet) {
    std::string list;
    for (const fs::path& f : files) list += (list.empty() ? "" : ", ") + f.string();
    char line[96];
    std::snprintf(line, sizeof line, "done in %.0f s; wrote ", sweep.info.wall_s);
    reporter.line(line + list);
  }

  // stdout only once every file is in place.
  if (o.json) {
    out << summary;
    return;
  }
  if (analysis.default_row) {
    const bench::Result& d = sweep.results[*analysis.default_row];
    char line[256];
    std::snprintf(line, sizeof line, "default tables: %.0f ns per pixel, sun-up median %.3g %%, p99 %.3g %%, max %.3g %%\n",
                  d.ns_per_pixel, 100 * d.errors.sun_up.median, 100 * d.errors.sun_up.p99, 100 * d.errors.sun_up.max);
    out << line;
  }
  if (!analysis.dominance.empty()) {
    std::size_t n = 0;
    std::string not_dominated;
    for (const bench::Dominance& x : analysis.dominance) {
      n += x.dominated ? 1 : 0;
      if (!x.dominated) not_dominated += (not_dominated.empty() ? "" : ", ") + x.raymarch;
    }
    out << "ray-march settings dominated by a table setting: " << n << " of " << analysis.dominance.size()
        << (not_dominated.empty() ? "" : " (not: " + not_dominated + ")") << '\n';
  }
  out << "results: " << results_json.string() << '\n';
}

}  // namespace skylut::cli
