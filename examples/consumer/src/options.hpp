// The consumer's command line: `--name value` pairs, numbers checked, nothing else.
#pragma once

#include <filesystem>
#include <string>

#include "camera.hpp"

namespace consumer {

struct Options {
  std::filesystem::path lut_dir;   // a baked directory (`skylut bake --out DIR`)
  std::filesystem::path out_exr;   // the linear image written
  std::filesystem::path glsl_dir = SKYLUT_CONSUMER_GLSL_DIR;  // holds skylut.glsl
  std::filesystem::path shader = SKYLUT_CONSUMER_SHADER;      // this example's sky.comp
  Camera camera;
  Sun sun;
  bool version = false;  // --version: print the skylut version it was built against, exit
};

// Throws std::invalid_argument naming the option at fault.
Options parse_options(int argc, char** argv);

// One-paragraph usage text.
std::string usage();

}  // namespace consumer
