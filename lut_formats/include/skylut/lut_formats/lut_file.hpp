// Reading, writing and validating skylut table files (docs/lut_format.md, schema 2) and the
// manifest of a baked directory. OpenEXR only: engines that read tables need no OpenCL, OIIO
// or GPU code.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "skylut/lut_formats/atomic_file.hpp"

namespace skylut::lut_formats {

// Schema 3: every file's channels are plain R, G, B, one scattering component per file (what
// three.js's EXRLoader, OpenImageIO, OpenEXR and Blender decode), the multiple scattering in a
// file of its own (scattering_multiple.exr). Schema 2 files are still read, except those whose
// Rayleigh values hold multiple scattering folded in (refused with a message to re-bake);
// schema 1 (layered channel names, Rayleigh and Mie in one scattering.exr) is refused likewise.
inline constexpr int kSchemaVersion = 3;
inline constexpr int kOldestSchemaVersion = 2;  // the oldest schema this reader reads
inline constexpr const char* kMappingId = "skylut-bruneton-split-horizon";
// Version 4: the multiple component (scattering_multiple.exr) has its own view axis, uniform
// in angle near the zenith and the nadir (docs/lut_format.md "Multiple scattering"); every other table is mapped as in
// version 3, so version 3 files without the multiple component are still read. Version 3: the
// scattering table's altitude and sun axes cover a scene profile's domain ("Domain"); the full
// domain is version 2's mapping.
inline constexpr int kMappingVersion = 4;
inline constexpr int kOldestMappingVersion = 3;  // the oldest this reader reads (not for "multiple")
inline constexpr const char* kRowOrder = "first-scanline-is-row-0";
inline constexpr const char* kTransmittanceFile = "transmittance.exr";
inline constexpr const char* kScatteringRayleighFile = "scattering_rayleigh.exr";
inline constexpr const char* kScatteringMieFile = "scattering_mie.exr";
inline constexpr const char* kScatteringMultipleFile = "scattering_multiple.exr";
// Schema 1's scattering file (both components): refused, named in the message to re-bake.
inline constexpr const char* kScatteringFile = "scattering.exr";
inline constexpr const char* kManifestFile = "skylut.json";
// Manifest version 3: one entry per file (tables.scattering_rayleigh / .scattering_mie /
// .scattering_multiple); version 2 manifests (no multiple-scattering file) are still read.
inline constexpr int kManifestVersion = 3;
inline constexpr int kOldestManifestVersion = 2;

// Scattering texels are ln(max(S H / d, kScatteringFloor)) (docs/lut_format.md); decoded
// values below kScatteringZero are exact zeros (fully shadowed rays).
inline constexpr double kScatteringFloor = 1e-30;
inline constexpr double kScatteringZero = 1e-25;

// cos of a sun zenith angle in degrees, exact at 0, 90 and 180 (the domain's bounds as the
// generator and every sampler compute them, docs/lut_format.md "Domain").
double sun_cosine(double zenith_deg);

// The multiple component's sun axis (docs/lut_format.md "Multiple scattering"): uniform in
// mu_s from the cosine of min(sun_zenith_max_deg, kMultipleSunZenithMaxDeg) to the cosine of
// sun_zenith_min_deg (one value when those meet). Below 110 deg the sky's multiple scattering is
// under 1e-8 of the day's (docs/accuracy.md "Iterated orders"): lookups there are clamped.
inline constexpr double kMultipleSunZenithMaxDeg = 110.0;
struct SunCosineRange {
  double lo = -1.0, hi = 1.0;
};

// Every problem with a table file or directory: the message names the file and the attribute,
// channel, size or texel at fault.
class LutError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class TableKind { transmittance, scattering };
const char* to_string(TableKind kind);  // "transmittance" / "scattering"

enum class Precision { float32, float16 };  // "float" / "half"; half only for scattering
const char* to_string(Precision p);

struct TableMetadata {
  int schema_version = kSchemaVersion;
  TableKind kind = TableKind::transmittance;
  int size_r = 0;
  int size_mu = 0;
  int size_mu_s = 0;            // scattering only
  int size_nu = 0;              // scattering only
  double mu_s_min = -0.5;       // scattering only
  // Scattering only: the domain of the altitude and sun axes (docs/lut_format.md "Domain") and
  // the components stored. An altitude_max_m below 0 means the top of the atmosphere (what
  // write_table writes); read tables always hold the value. min == max: one texel on that axis.
  double altitude_min_m = 0.0;
  double altitude_max_m = -1.0;
  double sun_zenith_min_deg = 0.0;
  double sun_zenith_max_deg = 180.0;
  bool rayleigh = true;
  bool mie = true;
  // The multiple-scattering component (orders >= 2, phases applied; docs/lut_format.md
  // "Multiple scattering"): present exactly when multiple_scattering is not "none".
  bool multiple = false;
  // Both tables: the scene profile that baked them (docs/profiles.md), as JSON; "" for none.
  std::string profile_json;
  // Scattering only: how the multiple component was computed: "none" (no component: single
  // scattering), "approx" (Hillaire 2020's source term) or "orders" (the iterated orders of
  // Bruneton 2017); skylut:multiple_scattering, absent in older tables (read as "none"). A
  // Rayleigh or Mie part file says "none": it holds single scattering only.
  std::string multiple_scattering = "none";
  double bottom_radius_m = 0.0;
  double top_radius_m = 0.0;
  std::string atmosphere_json;  // canonical atmosphere JSON
  std::string mapping = kMappingId;
  int mapping_version = kMappingVersion;
  std::string generator_version;
  std::string quadrature;
  int samples = 0;
  Precision precision = Precision::float32;
  std::string content_hash;     // "sha256:<hex>"; filled in by write_table / read_table

  int width() const;   // transmittance: size_mu;  scattering: size_nu * size_mu_s
  int height() const;  // transmittance: size_r;   scattering: size_r * size_mu
  // In spec order: R, G, B for a file (transmittance, or one scattering component); a
  // scattering table in memory with several components has rayleigh.R .. mie.B .. multiple.B,
  // those it holds in this order (never a file).
  std::vector<std::string> channel_names() const;
  double altitude_top_m() const;  // altitude_max_m, or the thickness when it is below 0
  // skylut:components: those held, comma-separated in the order rayleigh, mie, multiple
  // ("rayleigh,mie", "mie", "multiple", "rayleigh,mie,multiple", ...).
  std::string components() const;
  int component_count() const { return int(rayleigh) + int(mie) + int(multiple); }
  double mu_s_lo() const { return sun_cosine(sun_zenith_max_deg); }  // sun cosines of the domain
  double mu_s_hi() const { return sun_cosine(sun_zenith_min_deg); }
  // The multiple component's sun axis (kMultipleSunZenithMaxDeg).
  SunCosineRange multiple_mu_s_range() const;
  bool operator==(const TableMetadata&) const = default;
};

// A table in memory: `pixels` holds width * height * channels floats, row-major, row 0 first
// (= first scanline in the file), channels interleaved in channel_names() order. For a
// float16 table the values are those after rounding to half (what a reader gets back).
struct Table {
  TableMetadata meta;
  std::vector<float> pixels;

  int channels() const { return static_cast<int>(meta.channel_names().size()); }
  float at(int x, int y, int channel) const {
    return pixels[(static_cast<std::size_t>(y) * meta.width() + x) * channels() + channel];
  }
};

// The EXR compressions the format allows (docs/lut_format.md): zip (deflate, 16 lines per
// chunk), zips (deflate, 1 line per chunk), none. The deflate level is not stored in the file:
// every reader reads every level.
enum class Compression { zip, none, zips };
const char* to_string(Compression c);                          // "zip", "none", "zips"
std::optional<Compression> parse_compression(std::string_view text);  // the inverse

// zlib level of zip and zips writes: OpenEXR 3.1's default, so zip files keep their earlier
// bytes. On float tables the time is set by the incompressible mantissa bytes, not the level
// (docs/benchmarks.md "Writing the tables": levels 1, 4 and 6 took the same time within noise).
inline constexpr int kDefaultZipLevel = 4;

struct WriteOptions {
  Compression compression = Compression::zip;
  int zip_level = kDefaultZipLevel;  // zlib level 1..9 (zip and zips)
  // Threads compressing chunks (OpenEXR's global thread pool, raised to this count if smaller);
  // 0: std::thread::hardware_concurrency(). Chunks are compressed independently and written in
  // order, so the file's bytes do not depend on the count.
  int threads = 0;
  // Whether the destination's directory is fsynced after the rename (atomic_file.hpp).
  DirectorySync directory_sync = DirectorySync::after_rename;
};

// What was written to a file: its size and SHA-256 (hex, as file_sha256 gives it), computed
// from the bytes as they were written, so that a manifest need not read the file back.
struct WrittenFile {
  std::uintmax_t bytes = 0;
  std::string sha256;
  // The table's metadata as its header now holds it (content hash included), so that a
  // manifest need not read the header back either.
  std::optional<TableMetadata> meta;
};

// The components of a scattering table, in channel order.
enum class ScatteringComponent { rayleigh, mie, multiple };
const char* to_string(ScatteringComponent c);  // "rayleigh", "mie", "multiple"
bool holds(const TableMetadata& scattering, ScatteringComponent c);
// The first channel of component c in a table in memory (its R; G and B follow).
int first_channel(const TableMetadata& scattering, ScatteringComponent c);

// The files of a scattering table (docs/lut_format.md "Files of a baked directory"): one table
// per component, each with channels R, G, B and skylut:components naming its component.
std::vector<Table> scattering_parts(const Table& scattering);
// One of them; the table must hold that component.
Table scattering_part(const Table& scattering, ScatteringComponent c);
// The file name of a component (scattering_rayleigh.exr / _mie.exr / _multiple.exr) and of a part.
const char* scattering_part_file(ScatteringComponent c);
const char* scattering_part_file(const TableMetadata& part);
// The inverse: the parts of one bake (any may be absent, not all; multiple scattering needs the
// Rayleigh part) as one table in memory, channels in component order. Throws LutError naming
// `where` when they disagree on anything but the component and the content hash.
Table merge_scattering_parts(const Table* rayleigh, const Table* mie, const Table* multiple,
                             const std::string& where);

// Writes atomically: to a temporary file in the same directory, then rename(). On any error
// (invalid table, NaN/Inf texel, disk full, unwritable directory) the destination is left as
// it was and the temporary file is removed. Byte-reproducible: identical tables give identical
// files. Validates the table first (sizes, channel count, finiteness). Returns the content
// hash written; `written`, when given, receives the file's size and SHA-256. A float16 table's
// pixels are rounded to half when written. A table of more than three channels (a scattering
// table with both components) is refused: write its scattering_parts.
std::string write_table(const std::filesystem::path& path, const Table& table,
                        const WriteOptions& options = {}, WrittenFile* written = nullptr);

// The table files of a baked directory (docs/lut_format.md "Files of a baked directory"):
// transmittance.exr for `transmittance`, scattering_rayleigh.exr / _mie.exr / _multiple.exr for the
// components `scattering` holds (either may be null), each written with write_table on its own
// thread. `written_one`, when given, is called on the writing thread after each file (it must be
// thread-safe). Returns what was written, by file name; on any error every write has ended,
// the files not written are absent and the first error is thrown.
std::map<std::string, WrittenFile> write_table_files(const std::filesystem::path& dir, const Table* transmittance,
                                                     const Table* scattering, const WriteOptions& options = {},
                                                     const std::function<void(const std::string&)>& written_one = {});

// Rounds a float16 table's values to half as write_table stores them (Imath::half), so that
// the table in memory holds what read_table of its file returns; float32 tables are unchanged.
void round_to_stored_precision(Table& table);

// Reads and validates (docs/lut_format.md "Versioning rule"): rejects non-EXR or truncated
// files, unknown schema/table/mapping, missing attributes or channels, sizes that disagree,
// NaN/Inf texels, and a content hash that does not match the pixels.
Table read_table(const std::filesystem::path& path);

// Header only (no pixel read): what `skylut info` prints. Same attribute validation.
TableMetadata read_table_metadata(const std::filesystem::path& path);

// SHA-256 of the pixel data as defined in docs/lut_format.md ("sha256:" + hex).
std::string content_hash(const Table& table);
// SHA-256 of a whole file (as sha256sum prints it, hex only).
std::string file_sha256(const std::filesystem::path& path);

// --- baked directories ---------------------------------------------------------------------

struct ManifestEntry {
  TableKind kind;
  std::string file;       // relative to the directory
  TableMetadata meta;     // as in the file
  std::uintmax_t bytes = 0;
  std::string sha256;     // whole file
};

// One error statistic of a bake's verification (dimensionless relative errors).
struct VerifiedError {
  std::uint64_t count = 0;  // geometries it is taken over
  double median = 0.0, p99 = 0.0, max = 0.0;
};

// A bake's check of its own tables against the double-precision reference
// (docs/lut_format.md "verification"): `samples` geometries inside the tables' domain, drawn
// with `seed`, `twilight_samples` of them from the twilight focus and the rest from the uniform
// set (reference::focus_geometry_set), the reference evaluated to `reference_tolerance`.
struct Verification {
  std::uint64_t samples = 0;
  std::uint64_t seed = 0;
  std::uint64_t twilight_samples = 0;
  double reference_tolerance = 0.0;
  double seconds = 0.0;  // wall time of the verification (not in the manifest, which stays reproducible)
  std::optional<VerifiedError> transmittance;    // with a transmittance table
  std::optional<VerifiedError> radiance;         // all suns, floor 1e-4 x noon zenith radiance
  std::optional<VerifiedError> radiance_sun_up;  // sun zenith <= 90 deg, no floor
  // The geometry with the largest radiance error (or transmittance error without scattering).
  std::string worst_quantity;  // "radiance" or "transmittance"
  double worst_error = 0.0;
  double worst_altitude_m = 0.0, worst_view_zenith_deg = 0.0, worst_sun_zenith_deg = 0.0,
         worst_azimuth_deg = 0.0;
};

// One member of the runtime's parameter block (`struct SkylutParams`, runtime_glsl/
// skylut_params.glsl) by its GLSL name: one value for a float, three for a vec3.
struct ParamsMember {
  std::string name;
  std::vector<double> values;  // the block's float values, exactly
};

struct Manifest {
  int manifest_version = kManifestVersion;  // as read: kOldestManifestVersion .. kManifestVersion
  std::string generator_version;
  std::string atmosphere_json;
  std::vector<ManifestEntry> tables;
  std::string quadrature;
  int transmittance_samples = 0;
  int scattering_samples = 0;
  std::string profile_json;  // the scene profile (docs/profiles.md); "" when none is recorded
  // The bake's warnings: conditions under which the tables are known to be inaccurate (the
  // same text the bake printed on stderr); empty when none, and in manifests written before
  // the field existed.
  std::vector<std::string> warnings;
  // The bake's verification; absent when it was skipped (--verify 0) and in manifests written
  // before the field existed.
  std::optional<Verification> verification;
  // The parameter block the engine-table loader computes for these tables (with the default
  // sun angular radius), member by member in block order, and its exact std140 bytes in base64
  // (docs/lut_format.md "Manifest"): an engine without C++ uploads these. Empty in manifests
  // written before the fields existed; write_manifest writes what `base` holds.
  std::vector<ParamsMember> params;
  std::string params_std140_base64;
};

// Builds the manifest from the table files present in `dir` (reads their headers, hashes
// them) and writes DIR/skylut.json atomically.
// Whether two profile JSON texts agree on everything but which tables a bake wrote and their
// sizes (the "tables" and "sizes" fields; each table's metadata holds its own sizes): what the
// tables of one directory and its manifest must agree on. Texts that do not parse compare as text.
bool compatible_profiles(const std::string& json_a, const std::string& json_b);
// `written`: files of `dir` by name whose size and SHA-256 the caller has from writing them
// (write_table's WrittenFile); the others are read and hashed.
Manifest write_manifest(const std::filesystem::path& dir, const Manifest& base,
                        const std::map<std::string, WrittenFile>& written = {});
Manifest read_manifest(const std::filesystem::path& dir);  // parses and validates skylut.json

// `skylut check DIR`: the manifest parses, every listed file exists with the listed size and
// sha256, every table reads and validates (read_table), all tables share one atmosphere and
// generator version, and the manifest agrees with the files' metadata. Throws LutError with
// the first problem found.
void check_directory(const std::filesystem::path& dir);

// The same validation, keeping what it read: each table is read (and hashed) once.
struct BakedDirectory {
  Manifest manifest;
  std::optional<Table> transmittance, scattering;
};
BakedDirectory load_directory(const std::filesystem::path& dir);

// JSON text describing a table file or a directory (for `skylut info PATH --json`), and a
// human-readable version.
std::string describe_json(const std::filesystem::path& path);
std::string describe_text(const std::filesystem::path& path);

}  // namespace skylut::lut_formats
