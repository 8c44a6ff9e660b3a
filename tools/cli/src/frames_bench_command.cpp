// `skylut bench --frames`: the whole-frame benchmark of skylut::bench (bench/frame_bench.hpp).
#include "frames_bench_command.hpp"

#include <fstream>
#include <stdexcept>
#include <string>

#include "skylut/bench/frame_bench.hpp"
#include "skylut/cli/progress_reporter.hpp"
#include "skylut/render/image_output.hpp"
#include "skylut/vulkan/vulkan_compute.hpp"

namespace skylut::cli {

void run_frames_bench(const BenchOptions& o, const atmosphere::Atmosphere& atmosphere,
                      std::ostream& out, std::ostream& err) {
  namespace fs = std::filesystem;
  if (o.out_dir.empty()) throw InputError("--out DIR is required (where frames.json goes)");
  if (!o.docs.empty() || !o.configs.empty() || o.profiles || !o.plot_dir.empty())
    throw InputError("--frames takes --out, --quick, --repetitions, --device, --tolerance, --threads, --json and "
                     "--quiet only (--docs, --configs, --profiles and --plot-dir belong to the sweep)");
  std::error_code ec;
  if (fs::exists(o.out_dir, ec) && !fs::is_directory(o.out_dir, ec))
    throw InputError("--out = '" + o.out_dir.string() + "' exists and is not a directory");
  fs::create_directories(o.out_dir, ec);
  if (ec) throw InputError("--out = '" + o.out_dir.string() + "': cannot create the directory: " + ec.message());

  bench::FrameBenchOptions fo;
  fo.quick = o.quick;
  fo.repetitions = o.repetitions.value_or(o.quick ? 2 : 3);
  fo.opencl_device = o.device;
  fo.tolerance = o.tolerance;
  fo.threads = o.threads;
  ProgressReporter reporter(err, "bench: ", !o.quiet);
  if (!o.quiet) fo.progress = [&reporter](const std::string& line) { reporter.line(line); };
  bench::FrameBench b;
  try {
    b = bench::run_frame_bench(atmosphere, fo);
  } catch (const vulkan::VulkanUnavailable& e) {
    throw std::runtime_error(std::string("no Vulkan device: ") + e.what());
  }
  render::StagedFiles staged;
  auto write = [&](const fs::path& path, const std::string& text) {
    std::ofstream f(staged.stage(path), std::ios::binary);
    f << text;
    if (!f.flush()) throw InputError(path.string() + ": cannot write the file");
  };
  const std::string json = bench::frames_json(b);
  write(o.out_dir / "frames.json", json);
  write(o.out_dir / "frames_run.json", bench::frames_run_json(b));
  write(o.out_dir / "frames.md", bench::frames_markdown(b));
  staged.commit();
  if (o.json) out << json;
  else out << "results: " << (o.out_dir / "frames.json").string() << '\n';
}

}  // namespace skylut::cli
