// `skylut export`: parses nothing itself; the library (generator/export_directory.hpp) writes.
#include <nlohmann/json.hpp>

#include "skylut/cli/cli_commands.hpp"
#include "skylut/generator/export_directory.hpp"

namespace skylut::cli {

void run_export(const ExportCommand& c, std::ostream& out, std::ostream& err) {
  generator::ExportOptions options;
  try {
    options.format = generator::parse_export_format(c.format);
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }
  options.half = c.half;
  options.wait = c.wait;
  const auto files = generator::export_directory(c.dir, c.out, options, [&](const std::string& line) {
    if (!c.quiet) err << "export: " << line << '\n';
  });
  if (c.json) {
    nlohmann::ordered_json j = nlohmann::ordered_json::array();
    for (const auto& f : files)
      j.push_back({{"name", f.name}, {"file", (c.out / f.file).string()}, {"bytes", f.bytes}, {"sha256", f.sha256}});
    out << j.dump(2) << '\n';
    return;
  }
  for (const auto& f : files) out << (c.out / f.file).string() << "  " << f.bytes << " bytes  sha256 " << f.sha256 << '\n';
}

}  // namespace skylut::cli
