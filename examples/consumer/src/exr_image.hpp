// The consumer's output: linear float RGBA in an OpenEXR file, row 0 at the top, the layout
// `skylut render --out FILE.exr` writes, so the two can be compared texel for texel.
#pragma once

#include <filesystem>
#include <vector>

namespace consumer {

// `rgba`: width * height * 4 floats, row 0 first. Throws std::runtime_error naming the file.
void write_rgba_exr(const std::filesystem::path& path, int width, int height, const std::vector<float>& rgba);

}  // namespace consumer
