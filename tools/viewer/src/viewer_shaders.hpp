// The GLSL sources the viewer compiles at run time, embedded at build time
// (cmake/embed_files.cmake): the flattened runtime skylut_glsl330.glsl, sky_view.vert and
// sky_view.frag, as (file name, text) pairs.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace skylut::viewer::detail {

const std::vector<std::pair<std::string, std::string>>& embedded_viewer_shaders();

}  // namespace skylut::viewer::detail
