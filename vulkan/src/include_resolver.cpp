// File lookup for #include: the including file's directory, then the include directories.
// Resolved names are absolute, so nested includes know their own directory and the info log
// names real files.
#include "include_resolver.hpp"

#include <fstream>
#include <sstream>
#include <system_error>

namespace skylut::vulkan::detail {
namespace {

// glslang 12 has no include depth limit of its own: a file that includes itself without a
// guard would recurse until the stack overflows.
constexpr size_t kMaxIncludeDepth = 64;

bool is_file(const std::filesystem::path& p) {
  std::error_code ec;
  return std::filesystem::is_regular_file(p, ec);
}

}  // namespace

struct IncludeResolver::Loaded {
  std::string name, text;
  IncludeResult result;
  // For a failure, name is empty and text holds the message (glslang's convention).
  Loaded(std::string n, std::string t)
      : name(std::move(n)), text(std::move(t)), result(name, text.data(), text.size(), nullptr) {}
};

IncludeResolver::IncludeResolver(std::vector<std::filesystem::path> include_dirs)
    : dirs_(std::move(include_dirs)) {}
IncludeResolver::~IncludeResolver() = default;

IncludeResolver::IncludeResult* IncludeResolver::failure(std::string message) {
  loaded_.push_back(std::make_unique<Loaded>(std::string(), std::move(message)));
  return &loaded_.back()->result;
}

IncludeResolver::IncludeResult* IncludeResolver::load(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return failure("cannot read " + file.string());
  std::ostringstream text;
  text << in.rdbuf();
  std::error_code ec;
  std::filesystem::path name = std::filesystem::weakly_canonical(std::filesystem::absolute(file), ec);
  if (ec) name = file;
  loaded_.push_back(std::make_unique<Loaded>(name.string(), text.str()));
  return &loaded_.back()->result;
}

IncludeResolver::IncludeResult* IncludeResolver::includeLocal(const char* header, const char* includer,
                                                             size_t depth) {
  if (depth > kMaxIncludeDepth) return failure("includes nested deeper than 64 (a missing guard?)");
  const std::filesystem::path dir = std::filesystem::path(includer).parent_path();
  std::error_code ec;
  if (dir.empty() || !std::filesystem::is_directory(dir, ec)) return nullptr;
  const std::filesystem::path candidate = dir / header;
  return is_file(candidate) ? load(candidate) : nullptr;
}

IncludeResolver::IncludeResult* IncludeResolver::includeSystem(const char* header, const char* includer,
                                                              size_t depth) {
  if (depth > kMaxIncludeDepth) return failure("includes nested deeper than 64 (a missing guard?)");
  // Built with append(): GCC 12 at -O3 warns falsely (-Wrestrict) on chained operator+ here.
  std::string message = "'";
  message.append(header).append("' (included from ").append(includer);
  message.append(") not found in the include directories [");
  for (const auto& d : dirs_) {
    const std::filesystem::path candidate = d / header;
    if (is_file(candidate)) return load(candidate);
    if (&d != &dirs_.front()) message.append(", ");
    message.append(d.string());
  }
  message.append("]");
  return failure(std::move(message));
}

}  // namespace skylut::vulkan::detail
