// `skylut export`: a baked directory rewritten for engines without skylut's C++ (raw .bin
// textures laid out as the runtime uploads them) or for general EXR loaders (exr-rgb), written
// into a fresh sibling directory and swapped in as a bake is (docs/lut_format.md "Atomicity").
#include "skylut/generator/export_directory.hpp"

#include <cmath>
#include <cstring>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <system_error>

#include <Imath/half.h>
#include <nlohmann/json.hpp>

#include "bake_target.hpp"
#include "skylut/lut_formats/atomic_file.hpp"
#include "skylut/lut_formats/lut_file.hpp"
#include "skylut/runtime_cpp/engine_tables.hpp"
#include "skylut/runtime_cpp/params_export.hpp"
#include "skylut/version.hpp"

namespace skylut::generator {
namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

const char* to_string(ExportFormat format) { return format == ExportFormat::raw ? "raw" : "exr-rgb"; }

ExportFormat parse_export_format(const std::string& text) {
  if (text == "raw") return ExportFormat::raw;
  if (text == "exr-rgb") return ExportFormat::exr_rgb;
  throw std::invalid_argument("--format: '" + text + "'; allowed: raw, exr-rgb");
}

namespace {

bool little_endian_host() {
  const std::uint16_t one = 1;
  unsigned char first = 0;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

// The texture's floats as float32 or float16 bytes, little-endian. A value float16 cannot hold
// (beyond 65504) is refused naming the texel: the runtime would read Inf.
std::vector<char> texture_bytes(const runtime_cpp::EngineTexture& t, bool half, const fs::path& where) {
  if (!little_endian_host()) throw lut_formats::LutError(where.string() + ": this host is big-endian; the export writes little-endian values");
  std::vector<char> bytes;
  if (!half) {
    bytes.resize(t.rgba.size() * sizeof(float));
    std::memcpy(bytes.data(), t.rgba.data(), bytes.size());
    return bytes;
  }
  bytes.resize(t.rgba.size() * sizeof(std::uint16_t));
  for (std::size_t i = 0; i < t.rgba.size(); ++i) {
    const Imath::half h(t.rgba[i]);  // IEEE binary16, round to nearest even (Imath)
    if (!std::isfinite(static_cast<float>(h))) {
      const std::size_t texel = i / 4, x = texel % t.width, y = (texel / t.width) % t.height,
                        z = texel / (static_cast<std::size_t>(t.width) * t.height);
      throw lut_formats::LutError(where.string() + ": texel x=" + std::to_string(x) + " y=" + std::to_string(y) +
                                  " z=" + std::to_string(z) + " channel " + "RGBA"[i % 4] + ": " +
                                  std::to_string(t.rgba[i]) + " does not fit float16 (at most 65504); export "
                                  "without --half");
    }
    const std::uint16_t bits = h.bits();
    std::memcpy(bytes.data() + i * 2, &bits, 2);
  }
  return bytes;
}

void write_bytes(const fs::path& path, const std::vector<char>& bytes) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  f.close();
  if (!f) throw std::system_error(errno ? errno : EIO, std::generic_category(), "writing " + path.string());
  lut_formats::fsync_file(path);
}

ExportedFile listed(const fs::path& fresh, const std::string& name, const std::string& file) {
  ExportedFile e;
  e.name = name;
  e.file = file;
  e.bytes = fs::file_size(fresh / file);
  e.sha256 = lut_formats::file_sha256(fresh / file);
  return e;
}

Json params_json(const runtime_cpp::SkylutParamsBlock& block) {
  Json params = Json::object();
  for (const auto& m : runtime_cpp::params_members(block))
    params[m.name] = m.values.size() == 1 ? Json(m.values[0]) : Json(m.values);
  return params;
}

// raw: OUT/<texture>.bin and OUT/skylut.json (docs/cli.md "export").
std::vector<ExportedFile> write_raw(const fs::path& dir, const fs::path& fresh, const ExportOptions& options,
                                    const std::function<void(const std::string&)>& progress) {
  const runtime_cpp::EngineTables tables = runtime_cpp::load_engine_tables(dir);  // validated like check
  std::vector<ExportedFile> files;
  Json textures = Json::object();
  for (const auto* t : {&tables.transmittance, &tables.scattering_rayleigh, &tables.scattering_mie}) {
    if (!*t) continue;
    const runtime_cpp::EngineTexture& tex = **t;
    const std::string file = tex.name + ".bin";
    if (progress) progress("writing " + file);
    write_bytes(fresh / file, texture_bytes(tex, options.half, dir / file));
    files.push_back(listed(fresh, tex.name, file));
    Json j;
    j["file"] = file;
    j["dimensions"] = tex.dimensions;  // 2: sampler2D, 3: sampler3D
    j["width"] = tex.width;
    j["height"] = tex.height;
    j["depth"] = tex.depth;
    j["channels"] = 4;  // R, G, B, A (A unused, 0)
    j["type"] = options.half ? "float16" : "float32";
    j["gl_internal_format"] = options.half ? "RGBA16F" : "RGBA32F";
    j["gl_type"] = options.half ? "HALF_FLOAT" : "FLOAT";
    j["bytes"] = files.back().bytes;
    j["sha256"] = files.back().sha256;
    textures[tex.name] = j;
  }
  const lut_formats::Manifest source = lut_formats::read_manifest(dir);
  Json j;
  j["skylut_export_version"] = kRawExportVersion;
  j["format"] = "raw";
  j["generator_version"] = kVersion;
  j["source"] = {{"generator_version", source.generator_version},
                 {"manifest_sha256", lut_formats::file_sha256(dir / lut_formats::kManifestFile)}};
  j["byte_order"] = "little-endian";
  j["layout"] = "RGBA texels, x fastest, then y, then z; row y = 0 first (texture coordinate 0.5/height), no flip";
  j["textures"] = textures;
  j["glsl_defines"] = tables.glsl_defines;
  j["params"] = params_json(tables.params);
  j["params_std140_base64"] = runtime_cpp::base64_encode(runtime_cpp::params_std140_bytes(tables.params));
  if (progress) progress("writing skylut.json");
  lut_formats::atomic_write_text(fresh / lut_formats::kManifestFile, j.dump(2) + "\n");
  files.push_back(listed(fresh, "manifest", lut_formats::kManifestFile));
  return files;
}

// exr-rgb: the tables as plain R, G, B files and their manifest, a baked directory of its own.
std::vector<ExportedFile> write_exr_rgb(const fs::path& dir, const fs::path& fresh, const ExportOptions& options,
                                        const std::function<void(const std::string&)>& progress) {
  const lut_formats::BakedDirectory baked = lut_formats::load_directory(dir);  // validated like check
  std::vector<ExportedFile> files;
  std::optional<lut_formats::Table> scattering = baked.scattering;
  if (scattering && options.half) scattering->meta.precision = lut_formats::Precision::float16;  // rounded when written
  if (progress) progress("writing the table files");
  const std::map<std::string, lut_formats::WrittenFile> written = lut_formats::write_table_files(
      fresh, baked.transmittance ? &*baked.transmittance : nullptr, scattering ? &*scattering : nullptr);
  lut_formats::Manifest base = baked.manifest;
  // The block as the loader computes it now (a source manifest may predate the params fields).
  const atmosphere::Atmosphere atmosphere = atmosphere::parse_atmosphere_json(base.atmosphere_json, "skylut.json");
  runtime_cpp::set_manifest_params(
      base, runtime_cpp::make_params_block(atmosphere, baked.transmittance ? &baked.transmittance->meta : nullptr,
                                           baked.scattering ? &baked.scattering->meta : nullptr));
  if (progress) progress("writing skylut.json");
  const lut_formats::Manifest manifest = lut_formats::write_manifest(fresh, base, written);
  for (const lut_formats::ManifestEntry& e : manifest.tables)
    files.push_back(listed(fresh, fs::path(e.file).stem().string(), e.file));
  files.push_back(listed(fresh, "manifest", lut_formats::kManifestFile));
  return files;
}

}  // namespace

std::vector<ExportedFile> export_directory(const fs::path& dir, const fs::path& out, const ExportOptions& options,
                                           const std::function<void(const std::string&)>& progress) {
  // Read the source before touching OUT: bad input leaves OUT as it was.
  (void)lut_formats::read_manifest(dir);
  const fs::path target = detail::target_path(out);
  std::error_code ec;
  if (fs::equivalent(fs::absolute(dir), target, ec))
    throw lut_formats::LutError(out.string() + ": is the directory being exported; expected another --out");
  fs::create_directories(target.parent_path(), ec);
  if (ec) throw lut_formats::LutError(out.string() + ": cannot create the output directory's parent: " + ec.message());
  if (fs::exists(target, ec) && !fs::is_directory(target, ec))
    throw lut_formats::LutError(out.string() + ": exists and is not a directory; expected an export or a new name");
  const detail::BakeLock lock(target, options.wait);
  (void)detail::clean_stale_temporaries(target);
  const fs::path fresh = detail::create_fresh_directory(target, out);
  detail::RemoveUnlessCommitted cleanup{fresh};
  try {
    std::vector<ExportedFile> files = options.format == ExportFormat::raw ? write_raw(dir, fresh, options, progress)
                                                                          : write_exr_rgb(dir, fresh, options, progress);
    lut_formats::fsync_directory(fresh);
    detail::commit_directory(fresh, target);
    cleanup.committed = true;
    return files;
  } catch (const std::system_error& e) {
    throw lut_formats::LutError(out.string() + ": the export could not be written (" + e.what() +
                                "); the directory is as it was");
  }
}

}  // namespace skylut::generator
