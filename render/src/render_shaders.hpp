// The GLSL sources `skylut render` compiles at run time, embedded at build time
// (cmake/embed_files.cmake): the flattened runtime skylut_glsl450.glsl and sky_queries.comp,
// as (file name, text) pairs.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace skylut::render::detail {

const std::vector<std::pair<std::string, std::string>>& embedded_render_shaders();

}  // namespace skylut::render::detail
