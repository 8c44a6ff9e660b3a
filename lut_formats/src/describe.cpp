// describe_json / describe_text: what `skylut info PATH` prints for a table file or a baked
// directory.
#include <algorithm>
#include <cstdio>
#include <sstream>
#include <string>

#include "lut_internal.hpp"

namespace skylut::lut_formats {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

// Every metadata field, named as in the spec without the `skylut:` prefix (in the order of
// skylut:metadata_json), plus the derived image size, channel names and file size.
Json table_json(const fs::path& path, const TableMetadata& m) {
  Json j = Json::object();
  j["path"] = path.string();
  j["kind"] = "table";
  const Json fields = detail::metadata_fields(m);  // named: the loop below must not outlive it
  for (const auto& [key, value] : fields.items()) j[key] = value;
  if (!m.profile_json.empty()) {
    // read_table_metadata keeps the header's text as is: a damaged one is named, exit 2.
    try {
      j["profile"] = Json::parse(m.profile_json);
    } catch (const Json::exception& e) {
      detail::fail(path, std::string("skylut:profile: not valid JSON (") + e.what() +
                             "); expected a scene profile (docs/profiles.md)");
    }
  }
  j["width"] = m.width();
  j["height"] = m.height();
  j["channels"] = m.channel_names();
  j["atmosphere"] = Json::parse(m.atmosphere_json);  // validated by read_table_metadata
  std::error_code ec;
  const std::uintmax_t bytes = fs::file_size(path, ec);
  if (!ec) j["bytes"] = bytes;
  return j;
}

bool path_is_directory(const fs::path& path) {
  std::error_code ec;
  const auto status = fs::status(path, ec);
  if (!fs::exists(status)) detail::fail(path, "no such file or directory");
  return fs::is_directory(status);
}

Json directory_json(const fs::path& dir) {
  const Manifest manifest = read_manifest(dir);  // validates
  Json j = Json::object();
  j["path"] = dir.string();
  j["kind"] = "directory";
  j["manifest"] = detail::load_manifest_json(dir);
  Json tables = Json::object();
  for (const ManifestEntry& e : manifest.tables)
    tables[fs::path(e.file).stem().string()] = table_json(dir / e.file, read_table_metadata(dir / e.file));
  j["tables"] = tables;
  return j;
}

std::string scalar_text(const Json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_array()) {
    std::string out;
    for (const Json& x : v) out += (out.empty() ? "" : ", ") + scalar_text(x);
    return out;
  }
  return v.dump();
}

void indent_lines(std::ostringstream& out, const std::string& text, const std::string& pad) {
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) out << pad << line << "\n";
}

// `directory_atmosphere`: the atmosphere a directory listing printed already; a table whose
// own agrees (read_manifest checks that every table's does) names it instead of repeating it.
void table_text(std::ostringstream& out, const Json& t, const std::string& pad,
                const Json* directory_atmosphere = nullptr) {
  out << pad << t["path"].get<std::string>() << ": skylut " << t["table"].get<std::string>()
      << " table, schema " << t["schema_version"].dump() << "\n";
  for (auto it = t.begin(); it != t.end(); ++it) {
    if (it.key() == "path" || it.key() == "kind") continue;
    if (it.key() == "atmosphere") {
      if (directory_atmosphere &&
          detail::same_atmosphere(it.value().dump(), directory_atmosphere->dump())) {
        out << pad << "  atmosphere         the directory's, above (skylut:atmosphere agrees)\n";
        continue;
      }
      out << pad << "  atmosphere:\n";
      indent_lines(out, it.value().dump(2), pad + "    ");
      continue;
    }
    std::string key = it.key();
    key.resize(std::max<std::size_t>(key.size(), 18), ' ');
    out << pad << "  " << key << " " << scalar_text(it.value()) << "\n";
  }
}

}  // namespace

std::string describe_json(const fs::path& path) {
  const Json j = path_is_directory(path) ? directory_json(path)
                                    : table_json(path, read_table_metadata(path));
  return j.dump(2) + "\n";
}

std::string describe_text(const fs::path& path) {
  std::ostringstream out;
  if (!path_is_directory(path)) {
    table_text(out, table_json(path, read_table_metadata(path)), "");
    return out.str();
  }
  const Json d = directory_json(path);
  const Json& m = d["manifest"];
  out << d["path"].get<std::string>() << ": baked skylut directory (manifest version "
      << m["skylut_manifest_version"].dump() << ")\n";
  out << "  generator_version  " << m["generator_version"].get<std::string>() << "\n";
  const Json& q = m["quadrature"];
  out << "  quadrature         " << q["rule"].get<std::string>() << " (transmittance "
      << q["transmittance_samples"].dump() << " samples, scattering "
      << q["scattering_samples"].dump() << " samples)\n";
  for (auto it = m["tables"].begin(); it != m["tables"].end(); ++it) {
    const Json& e = it.value();
    out << "  " << it.key() << ": " << e["file"].get<std::string>() << ", "
        << e["width"].dump() << " x " << e["height"].dump() << ", "
        << e["precision"].get<std::string>() << ", " << e["bytes"].dump()
        << " bytes, sha256 " << e["sha256"].get<std::string>() << "\n";
  }
  if (const auto w = m.find("warnings"); w != m.end() && !w->empty()) {
    out << "  warnings           " << w->size() << " (recorded by the bake: the tables are known to be inaccurate)\n";
    for (const Json& text : *w) out << "    warning: " << text.get<std::string>() << "\n";
  }
  if (const auto v = m.find("verification"); v != m.end()) {
    const Json& vj = *v;
    out << "  verification       " << vj["samples"].dump() << " geometries against the reference ("
        << vj["twilight_samples"].dump() << " from the twilight set, seed " << vj["seed"].dump()
        << ", tolerance " << vj["reference_tolerance"].dump() << ")\n";
    for (const char* key : {"transmittance", "radiance", "radiance_sun_up"}) {
      if (!vj.contains(key)) continue;
      const Json& e = vj[key];
      char line[200];
      std::snprintf(line, sizeof line, "    %-16s n=%-6s median %.3e  p99 %.3e  max %.3e\n", key,
                    e["count"].dump().c_str(), e["median"].get<double>(), e["p99"].get<double>(),
                    e["max"].get<double>());
      out << line;
    }
    const Json& w = vj["worst"];
    char line[240];
    std::snprintf(line, sizeof line,
                  "    worst            %s %.3e at %.1f m, view zenith %.4f deg, sun zenith %.3f deg, azimuth %.1f deg\n",
                  w["quantity"].get<std::string>().c_str(), w["error"].get<double>(), w["altitude_m"].get<double>(),
                  w["view_zenith_deg"].get<double>(), w["sun_zenith_deg"].get<double>(), w["azimuth_deg"].get<double>());
    out << line;
  }
  out << "  atmosphere:\n";
  indent_lines(out, m["atmosphere"].dump(2), "    ");
  for (auto it = d["tables"].begin(); it != d["tables"].end(); ++it) {
    out << "\n";
    table_text(out, it.value(), "", &m["atmosphere"]);
  }
  return out.str();
}

}  // namespace skylut::lut_formats
