// Pieces shared by the lut_formats sources: error messages, metadata validation, hashing and the
// atomic-write helper. Not installed; not part of the public interface.
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "skylut/atmosphere/atmosphere.hpp"
#include "skylut/lut_formats/lut_file.hpp"

namespace skylut::lut_formats::detail {

// Throws LutError("<where>: <what>").
[[noreturn]] void fail(const std::string& where, const std::string& what);
[[noreturn]] inline void fail(const std::filesystem::path& where, const std::string& what) {
  fail(where.string(), what);
}

// Shortest text that reads back as the same double ("6360000", "-0.5", "nan").
std::string format_number(double value);
// "\"text\"" with control characters and quotes escaped, for messages.
std::string quote(std::string_view text);

std::optional<TableKind> parse_table_kind(std::string_view text);
std::optional<Precision> parse_precision(std::string_view text);

// Semantic checks shared by the writer and the reader: schema/mapping versions, sizes, radii,
// the atmosphere JSON (parses; radii agree), quadrature, precision. Messages are prefixed with
// `where` (the file) and name the `skylut:` attribute at fault. Returns the parsed atmosphere.
atmosphere::Atmosphere validate_metadata(const TableMetadata& meta, const std::string& where);

// Number of floats a table of this metadata holds (width * height * channels); throws on
// overflow.
std::size_t pixel_count(const TableMetadata& meta, const std::string& where);

// Checks every texel is finite (and, for float16, stays finite when rounded to half); the
// message names x, y, channel and value.
void check_finite(const TableMetadata& meta, const float* pixels, const std::string& where);

// "sha256:<hex>" over `count` values in the order given, 4 bytes (float32) or 2 bytes (the
// value rounded to half) each, little-endian.
std::string pixel_hash(const float* pixels, std::size_t count, Precision precision);
// SHA-256 of a byte range, hex only (what file_sha256 gives for a file holding those bytes).
std::string bytes_sha256(const char* data, std::size_t size);

bool is_sha256_hex(std::string_view text);       // 64 lowercase hex digits
bool is_content_hash(std::string_view text);     // "sha256:" + 64 lowercase hex digits

// Equality of two atmosphere JSON texts as atmospheres (field by field), not as text.
bool same_atmosphere(const std::string& json_a, const std::string& json_b);

// The manifest DIR/skylut.json as parsed JSON (key order kept). Throws LutError
// "DIR: no skylut.json; is this a baked directory?" when absent, or naming the file when it is
// not JSON. No validation beyond that: read_manifest validates.
nlohmann::ordered_json load_manifest_json(const std::filesystem::path& dir);

// Checks that a table's metadata agrees with the manifest's common fields (generator version,
// atmosphere, quadrature rule and the samples for its kind); `where` names the table file.
void check_agrees_with_manifest(const Manifest& manifest, const TableMetadata& meta,
                                const std::string& where);

// The table files of a directory, in manifest order: transmittance.exr, scattering_rayleigh.exr,
// scattering_mie.exr, scattering_multiple.exr; `key` is the manifest's tables key (the file
// name without .exr).
struct TableFileName {
  TableKind kind;
  const char* file;
  const char* key;
  const char* component;  // "" for transmittance, else "rayleigh" / "mie" / "multiple"
};
const std::vector<TableFileName>& table_file_names();
// The skylut: attributes of a table (all but skylut:atmosphere and skylut:profile), named
// without the prefix, in the spec's order; content_hash is meta's.
nlohmann::ordered_json metadata_fields(const TableMetadata& meta);
// The same as one JSON object text with `content_hash` (skylut:metadata_json).
std::string metadata_json(const TableMetadata& meta, const std::string& content_hash);

}  // namespace skylut::lut_formats::detail
