// `skylut info DIR --params`: the parameter block an engine uploads, by GLSL member name and as
// its std140 bytes in base64 (docs/cli.md "info"), computed by the engine-table loader.
#include <iomanip>
#include <sstream>

#include <nlohmann/json.hpp>

#include "skylut/cli/cli_commands.hpp"
#include "skylut/runtime_cpp/params_export.hpp"

namespace skylut::cli {

void run_info_params(const std::filesystem::path& dir, bool json, std::ostream& out) {
  const runtime_cpp::EngineTables tables = runtime_cpp::load_engine_tables(dir);  // validated like check
  const auto members = runtime_cpp::params_members(tables.params);
  const std::string base64 = runtime_cpp::base64_encode(runtime_cpp::params_std140_bytes(tables.params));
  // A manifest that carries the block must carry this one: the loader's, for the same tables.
  const lut_formats::Manifest manifest = lut_formats::read_manifest(dir);
  if (!manifest.params_std140_base64.empty() && manifest.params_std140_base64 != base64)
    throw lut_formats::LutError((dir / lut_formats::kManifestFile).string() +
                                ": params_std140_base64: differs from the block the loader computes for these "
                                "tables; expected " + base64 + " (re-bake, or remove the params fields)");
  if (json) {
    nlohmann::ordered_json params = nlohmann::ordered_json::object();
    for (const auto& m : members)
      params[m.name] = m.values.size() == 1 ? nlohmann::ordered_json(m.values[0]) : nlohmann::ordered_json(m.values);
    nlohmann::ordered_json j = {{"params", params}, {"params_std140_base64", base64},
                                {"bytes", sizeof tables.params}};
    out << j.dump(2) << '\n';
    return;
  }
  out << "parameter block (struct SkylutParams, std140, " << sizeof tables.params << " bytes):\n";
  for (const auto& m : members) {
    std::ostringstream values;
    values << std::setprecision(9);  // enough digits to give the float back exactly
    for (std::size_t i = 0; i < m.values.size(); ++i) values << (i ? " " : "") << m.values[i];
    out << "  " << std::left << std::setw(38) << m.name << values.str() << '\n';
  }
  out << "params_std140_base64: " << base64 << '\n';
}

}  // namespace skylut::cli
