// The viewer's per-frame sky-view texture (runtime_glsl/skylut_skyview.glsl): an RGBA32F
// texture of the size runtime_cpp::skyview_size gives, drawn each frame for the camera's
// altitude and sun by shaders/skyview_build.frag, then sampled by the sky pass (mode "skyview").
#pragma once

#define GL_GLEXT_PROTOTYPES 1
#include <GL/glcorearb.h>

#include <string>

#include "skylut/runtime_cpp/skyview.hpp"

namespace skylut::viewer {

// Sets the `SkylutSkyView skyview` uniform struct of `program` (in use) from the block.
void set_skyview_uniforms(GLuint program, const runtime_cpp::SkylutSkyViewBlock& block);

class SkyViewPass {
 public:
  SkyViewPass() = default;
  SkyViewPass(const SkyViewPass&) = delete;
  SkyViewPass& operator=(const SkyViewPass&) = delete;
  ~SkyViewPass() = default;  // GL objects go with release(), while the context lives
  void release();

  // Compiles the build program for the runtime's switches `defines` (throws the viewer's
  // error with the driver's log); keeps the texture.
  void build_program(const std::string& flat_runtime, const std::string& vertex, const std::string& fragment,
                     const std::string& defines);
  // Draws the texture for `block` (size, camera altitude, sun) in `blocks` blocks of columns
  // (runtime_cpp::SkyViewSize::blocks) with the tables bound on units 0, 1, 2 and the parameter
  // block on binding 0; leaves the default framebuffer bound. Returns the wall time of the draw
  // to glFinish, ms.
  double draw(const runtime_cpp::SkylutSkyViewBlock& block, int blocks, GLuint vao);

  GLuint texture() const { return texture_; }

 private:
  void resize(int width, int height);
  GLuint program_ = 0, framebuffer_ = 0, texture_ = 0;
  int width_ = 0, height_ = 0;
};

}  // namespace skylut::viewer
