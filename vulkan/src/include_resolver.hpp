// glslang's #include callback over the file system. Debian's glslang 12 does not install
// DirStackFileIncluder (StandAlone/), so this is the small replacement.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <glslang/Public/ShaderLang.h>

namespace skylut::vulkan::detail {

class IncludeResolver : public glslang::TShader::Includer {
 public:
  explicit IncludeResolver(std::vector<std::filesystem::path> include_dirs);
  ~IncludeResolver() override;

  // "file": the including file's directory (glslang then falls back to includeSystem).
  IncludeResult* includeLocal(const char* header, const char* includer, size_t depth) override;
  // <file>, and "file" not found locally: include_dirs in order.
  IncludeResult* includeSystem(const char* header, const char* includer, size_t depth) override;
  // Results live until the resolver does (one compile).
  void releaseInclude(IncludeResult*) override {}

 private:
  struct Loaded;  // a result and the text it points into
  IncludeResult* load(const std::filesystem::path& file);
  IncludeResult* failure(std::string message);

  std::vector<std::filesystem::path> dirs_;
  std::vector<std::unique_ptr<Loaded>> loaded_;
};

}  // namespace skylut::vulkan::detail
