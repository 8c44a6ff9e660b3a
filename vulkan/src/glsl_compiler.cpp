// compile_compute_shader(): glslang front end (Vulkan rules, SPIR-V 1.3 for Vulkan 1.1),
// link, SPIR-V generation with SPIRV-Tools validation. Failures carry the full logs.
#include <cstring>
#include <string>
#include <vector>

#include <glslang/Public/ResourceLimits.h>
#include <glslang/Public/ShaderLang.h>
#include <glslang/SPIRV/GlslangToSpv.h>

#include "include_resolver.hpp"
#include "skylut/vulkan/vulkan_compute.hpp"

namespace skylut::vulkan {
namespace {

// glslang's process-wide tables: built once, on first use, torn down at exit (glslang 12
// counts its clients, so other users in the same process are unaffected).
void ensure_glslang_process() {
  struct Process {
    Process() { glslang::InitializeProcess(); }
    ~Process() { glslang::FinalizeProcess(); }
  };
  static Process process;
}

// "NAME", "NAME VALUE" or "NAME=VALUE" -> "#define NAME VALUE\n".
std::string define_line(const std::string& d, const std::string& shader_name) {
  if (d.empty() || d.find_first_of("\r\n") != std::string::npos)
    throw VulkanError(shader_name + ": define '" + d + "' is empty or spans lines");
  std::string body = d;
  const auto eq = body.find('=');
  const auto space = body.find_first_of(" \t(");
  if (eq != std::string::npos && (space == std::string::npos || eq < space)) body[eq] = ' ';
  return "#define " + body + "\n";
}

bool has_warning(const char* log) { return log != nullptr && std::strstr(log, "WARNING:") != nullptr; }

std::string logs(const char* a, const char* b) {
  std::string out = a ? a : "";
  if (b && *b) out += b;
  return out;
}

}  // namespace

std::vector<std::uint32_t> compile_compute_shader(const std::string& source, const std::string& name,
                                                  const std::vector<std::filesystem::path>& include_dirs,
                                                  const std::vector<std::string>& defines,
                                                  bool warnings_as_errors) {
  ensure_glslang_process();

  // The preamble is read as if it followed the shader's #version line. Includes are always
  // on, so files of the GLSL runtime need no #extension line of their own.
  std::string preamble = "#extension GL_GOOGLE_include_directive : require\n";
  for (const std::string& d : defines) preamble += define_line(d, name);

  glslang::TShader shader(EShLangCompute);
  const char* text = source.c_str();
  const int length = static_cast<int>(source.size());
  const char* names = name.c_str();
  shader.setStringsWithLengthsAndNames(&text, &length, &names, 1);
  shader.setPreamble(preamble.c_str());
  shader.setEntryPoint("main");
  shader.setEnvInput(glslang::EShSourceGlsl, EShLangCompute, glslang::EShClientVulkan, 100);
  shader.setEnvClient(glslang::EShClientVulkan, glslang::EShTargetVulkan_1_1);
  shader.setEnvTarget(glslang::EShTargetSpv, glslang::EShTargetSpv_1_3);

  const auto messages = static_cast<EShMessages>(EShMsgDefault | EShMsgSpvRules | EShMsgVulkanRules);
  constexpr int kDefaultVersion = 450;  // when the source declares no #version
  detail::IncludeResolver includer(include_dirs);
  if (!shader.parse(GetDefaultResources(), kDefaultVersion, false, messages, includer))
    throw VulkanError("GLSL compile of " + name + " failed:\n" +
                      logs(shader.getInfoLog(), shader.getInfoDebugLog()));
  if (warnings_as_errors && has_warning(shader.getInfoLog()))
    throw VulkanError("GLSL compile of " + name + " has warnings (treated as errors):\n" +
                      logs(shader.getInfoLog(), shader.getInfoDebugLog()));

  glslang::TProgram program;
  program.addShader(&shader);
  if (!program.link(messages))
    throw VulkanError("GLSL link of " + name + " failed:\n" +
                      logs(program.getInfoLog(), program.getInfoDebugLog()));
  if (warnings_as_errors && has_warning(program.getInfoLog()))
    throw VulkanError("GLSL link of " + name + " has warnings (treated as errors):\n" +
                      logs(program.getInfoLog(), program.getInfoDebugLog()));

  std::vector<unsigned int> spirv;
  spv::SpvBuildLogger logger;
  glslang::SpvOptions options;
  options.validate = true;  // SPIRV-Tools validator: catches code-generation problems here
  glslang::GlslangToSpv(*program.getIntermediate(EShLangCompute), spirv, &logger, &options);
  const std::string spv_log = logger.getAllMessages();
  if (spv_log.find("error") != std::string::npos || (warnings_as_errors && !spv_log.empty()))
    throw VulkanError("SPIR-V generation for " + name + " failed:\n" + spv_log);
  if (spirv.empty()) throw VulkanError("SPIR-V generation for " + name + " produced nothing");
  return {spirv.begin(), spirv.end()};
}

}  // namespace skylut::vulkan
