// The sky-view build pass of the viewer: framebuffer, texture and timed draw.
#include "skyview_pass.hpp"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <algorithm>

#include "skylut/viewer/viewer.hpp"

namespace skylut::viewer {
namespace {

GLuint compile(GLenum type, const std::string& source, const char* what) {
  const GLuint s = glCreateShader(type);
  const char* text = source.c_str();
  glShaderSource(s, 1, &text, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    GLint n = 0;
    glGetShaderiv(s, GL_INFO_LOG_LENGTH, &n);
    std::string log(static_cast<std::size_t>(std::max(n, 1)), '\0');
    glGetShaderInfoLog(s, n, nullptr, log.data());
    glDeleteShader(s);
    throw ViewerError(std::string(what) + " does not compile: " + log);
  }
  return s;
}

}  // namespace

void set_skyview_uniforms(GLuint program, const runtime_cpp::SkylutSkyViewBlock& b) {
  glUniform1f(glGetUniformLocation(program, "skyview.size_nu"), b.size_nu);
  glUniform1f(glGetUniformLocation(program, "skyview.size_mu"), b.size_mu);
  glUniform1f(glGetUniformLocation(program, "skyview.altitude_m"), b.altitude_m);
  glUniform1f(glGetUniformLocation(program, "skyview.mu_s"), b.mu_s);
}

void SkyViewPass::release() {
  if (program_) glDeleteProgram(program_);
  if (framebuffer_) glDeleteFramebuffers(1, &framebuffer_);
  if (texture_) glDeleteTextures(1, &texture_);
  program_ = framebuffer_ = texture_ = 0;
  width_ = height_ = 0;
}

void SkyViewPass::build_program(const std::string& flat_runtime, const std::string& vertex,
                                const std::string& fragment, const std::string& defines) {
  const GLuint vs = compile(GL_VERTEX_SHADER, "#version 330 core\n" + vertex, "the viewer's vertex shader");
  const GLuint fs = compile(GL_FRAGMENT_SHADER, "#version 330 core\n" + defines + flat_runtime + "\n" + fragment,
                            "the viewer's sky-view build shader (skylut_glsl330.glsl + skyview_build.frag)");
  const GLuint p = glCreateProgram();
  glAttachShader(p, vs);
  glAttachShader(p, fs);
  glLinkProgram(p);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    GLint n = 0;
    glGetProgramiv(p, GL_INFO_LOG_LENGTH, &n);
    std::string log(static_cast<std::size_t>(std::max(n, 1)), '\0');
    glGetProgramInfoLog(p, n, nullptr, log.data());
    glDeleteProgram(p);
    throw ViewerError("the viewer's sky-view build program does not link: " + log);
  }
  glUniformBlockBinding(p, glGetUniformBlockIndex(p, "SkylutBlock"), 0);
  glUseProgram(p);
  glUniform1i(glGetUniformLocation(p, "transmittance_texture"), 0);
  glUniform1i(glGetUniformLocation(p, "rayleigh_texture"), 1);
  glUniform1i(glGetUniformLocation(p, "mie_texture"), 2);
  glUseProgram(0);
  if (program_) glDeleteProgram(program_);
  program_ = p;
}

void SkyViewPass::resize(int width, int height) {
  if (width == width_ && height == height_ && texture_) return;
  if (!texture_) glGenTextures(1, &texture_);
  if (!framebuffer_) glGenFramebuffers(1, &framebuffer_);
  // RGBA32F, linear, clamp to edge (runtime_glsl/skylut_skyview.glsl "Layout").
  glBindTexture(GL_TEXTURE_2D, texture_);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, width, height, 0, GL_RGBA, GL_FLOAT, nullptr);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glBindTexture(GL_TEXTURE_2D, 0);
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, texture_, 0);
  const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  if (status != GL_FRAMEBUFFER_COMPLETE)
    throw ViewerError("the sky-view texture (RGBA32F " + std::to_string(width) + "x" + std::to_string(height) +
                      ") cannot be a render target on this driver (framebuffer status " + std::to_string(status) + ")");
  width_ = width;
  height_ = height;
}

double SkyViewPass::draw(const runtime_cpp::SkylutSkyViewBlock& block, int blocks, GLuint vao) {
  resize(blocks * static_cast<int>(block.size_nu), static_cast<int>(block.size_mu));
  // Timed like the sky pass: glFinish on both sides (GL timer queries on llvmpipe time only the
  // submission).
  glFinish();
  const double t0 = glfwGetTime();
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
  glViewport(0, 0, width_, height_);
  glUseProgram(program_);
  set_skyview_uniforms(program_, block);
  glBindVertexArray(vao);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glBindVertexArray(0);
  glUseProgram(0);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glFinish();
  return (glfwGetTime() - t0) * 1e3;
}

}  // namespace skylut::viewer
