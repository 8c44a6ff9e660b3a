// The generator's OpenCL program as embedded: bake.cl with every #include inlined at build time
// (runtime_glsl/flatten_glsl.py), so it holds every shared-math file and names each with a
// `#line 1 "file"` marker (kernel build logs then name the original file and line).
#include <filesystem>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "kernel_source.hpp"

namespace {

TEST(KernelSource, HoldsEverySharedMathFileOnceWithLineMarkers) {
  const std::string program = skylut::generator::detail::generator_program_source();
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(SKYLUT_SHARED_MATH_DIR)) {
    if (entry.path().extension() != ".glsl") continue;
    const std::string marker = "#line 1 \"skylut_math/" + entry.path().filename().string() + "\"\n";
    const auto at = program.find(marker);
    EXPECT_NE(at, std::string::npos) << entry.path() << " is not in the OpenCL program: is it "
                                     << "#included by skylut_math.glsl?";
    if (at != std::string::npos) {
      EXPECT_EQ(program.find(marker, at + 1), std::string::npos) << entry.path() << " inlined twice";
    }
    ++files;
  }
  EXPECT_GE(files, 7);  // skylut_math.glsl and the six files it includes
  EXPECT_NE(program.find("#line 1 \"prelude.cl\"\n"), std::string::npos);
  EXPECT_NE(program.find("#line 1 \"bake.cl\"\n"), std::string::npos);
}

TEST(KernelSource, NoIncludeIsLeft) {
  std::istringstream lines(skylut::generator::detail::generator_program_source());
  std::string line;
  int number = 0;
  while (std::getline(lines, line)) {
    ++number;
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] != '#') continue;
    EXPECT_EQ(line.find("include", first), std::string::npos) << "line " << number << ": " << line;
  }
  EXPECT_GT(number, 500);  // the whole program, not an empty string
}

}  // namespace
