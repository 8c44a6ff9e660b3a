// skylut_consumer: an engine's use of an installed skylut, end to end (docs/integrating.md):
// load a baked directory into what the GPU samples, render one sky image on Vulkan with the
// installed GLSL runtime, write it. Exit 0 written, 2 bad arguments or tables, 1 anything
// else; 77 where no Vulkan device exists (the test skips, as the project's tests do).
#include <exception>
#include <iostream>

#include "exr_image.hpp"
#include "options.hpp"
#include "sky_pass.hpp"
#include "skylut/runtime_cpp/engine_tables.hpp"
#include "skylut/lut_formats/lut_file.hpp"
#include "skylut/version.hpp"
#include "skylut/vulkan/vulkan_compute.hpp"

int main(int argc, char** argv) {
  consumer::Options options;
  try {
    options = consumer::parse_options(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "skylut_consumer: " << e.what() << "\n" << consumer::usage();
    return 2;
  }
  if (options.version) {
    // The header's version and the package version CMake found: the same for a sound install.
    std::cout << "skylut " << skylut::kVersion << " (package " << SKYLUT_CONSUMER_PACKAGE_VERSION
              << ", table schema " << skylut::lut_formats::kSchemaVersion << ")\n";
    return 0;
  }

  skylut::runtime_cpp::EngineTables tables;
  try {
    tables = skylut::runtime_cpp::load_engine_tables(options.lut_dir);  // validates like `skylut check`
  } catch (const std::exception& e) {
    std::cerr << "skylut_consumer: " << e.what() << "\n";
    return 2;
  }

  try {
    skylut::vulkan::ComputeContext context = skylut::vulkan::ComputeContext::create();
    const std::vector<float> image = consumer::render_sky(
        context, tables, {options.glsl_dir, options.shader}, options.camera, options.sun);
    consumer::write_rgba_exr(options.out_exr, options.camera.width_px, options.camera.height_px, image);
    std::cerr << "skylut_consumer: " << options.out_exr.string() << " (" << options.camera.width_px << "x"
              << options.camera.height_px << ") on " << context.device_name() << "\n";
  } catch (const skylut::vulkan::VulkanUnavailable& e) {
    std::cerr << "skylut_consumer: no Vulkan device: " << e.what() << "\n";
    return 77;
  } catch (const std::exception& e) {
    std::cerr << "skylut_consumer: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
