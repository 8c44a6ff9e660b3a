// write_table / read_table / read_table_metadata: the OpenEXR side of docs/lut_format.md.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <exception>
#include <stdexcept>
#include <fstream>
#include <future>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <Imath/half.h>
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfDoubleAttribute.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfIO.h>
#include <OpenEXR/ImfIntAttribute.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfPartType.h>
#include <OpenEXR/ImfStringAttribute.h>
#include <OpenEXR/ImfThreading.h>

#include "lut_internal.hpp"
#include "skylut/lut_formats/atomic_file.hpp"
#include "skylut/lut_formats/exr_table_reader.hpp"

namespace skylut::lut_formats {
namespace {

using detail::fail;
using detail::quote;

std::string box_text(const Imath::Box2i& box) {
  return std::string("(") + std::to_string(box.min.x) + ", " + std::to_string(box.min.y) + ") - (" +
         std::to_string(box.max.x) + ", " + std::to_string(box.max.y) + ")";
}

std::string join(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

const char* pixel_type_name(Imf::PixelType type) {
  switch (type) {
    case Imf::UINT: return "UINT";
    case Imf::HALF: return "HALF";
    case Imf::FLOAT: return "FLOAT";
    default: return "unknown";
  }
}

// Typed access to the skylut: attributes of a header; every message names the attribute.
class AttributeReader {
 public:
  AttributeReader(const Imf::Header& header, const std::string& where)
      : header_(header), where_(where) {}

  template <class Attr>
  const Attr* find(const char* name, const char* type) const {
    const auto it = header_.find(name);
    if (it == header_.end())
      fail(where_, std::string(name) + ": missing; expected " + article(type) + " attribute");
    const auto* typed = dynamic_cast<const Attr*>(&it.attribute());
    if (!typed)
      fail(where_, std::string(name) + ": attribute of type " + it.attribute().typeName() +
                       "; expected " + type);
    return typed;
  }
  bool has(const char* name) const { return header_.find(name) != header_.end(); }
  int get_int(const char* name) const { return find<Imf::IntAttribute>(name, "int")->value(); }
  double get_double(const char* name) const {
    return find<Imf::DoubleAttribute>(name, "double")->value();
  }
  std::string get_string(const char* name) const {
    return find<Imf::StringAttribute>(name, "string")->value();
  }

 private:
  static std::string article(const char* type) {
    return std::string(type[0] == 'i' ? "an " : "a ") + type;
  }
  const Imf::Header& header_;
  const std::string& where_;
};

// Parses and validates the header of a table file (everything except the pixels).
TableMetadata metadata_from_header(const Imf::Header& header, const std::string& where) {
  const AttributeReader attrs(header, where);
  TableMetadata meta;
  // Versioning rule first: a file of another schema may lack or redefine anything below.
  meta.schema_version = attrs.get_int("skylut:schema_version");
  if (meta.schema_version == 1)
    fail(where, "skylut:schema_version: 1 (the previous layout: layered channel names, Rayleigh and Mie in "
                "one scattering.exr); this reader implements " + std::to_string(kSchemaVersion) +
                " (plain R, G, B channels, one component per file): re-bake the directory with this "
                "version's `skylut bake ... --out DIR` (the same atmosphere and options; docs/lut_format.md "
                "\"Versioning rule\")");
  if (meta.schema_version < kOldestSchemaVersion || meta.schema_version > kSchemaVersion)
    fail(where, "skylut:schema_version: " + std::to_string(meta.schema_version) + "; expected " +
                    std::to_string(kOldestSchemaVersion) + " to " + std::to_string(kSchemaVersion) +
                    " (the schemas this reader implements)");
  const std::string table = attrs.get_string("skylut:table");
  const auto kind = detail::parse_table_kind(table);
  if (!kind)
    fail(where, "skylut:table: " + quote(table) + "; expected \"transmittance\" or \"scattering\"");
  meta.kind = *kind;
  meta.mapping = attrs.get_string("skylut:mapping");
  if (meta.mapping != kMappingId)
    fail(where, "skylut:mapping: " + quote(meta.mapping) + "; expected " + quote(kMappingId));
  meta.mapping_version = attrs.get_int("skylut:mapping_version");
  if (meta.mapping_version < kOldestMappingVersion || meta.mapping_version > kMappingVersion)
    fail(where, "skylut:mapping_version: " + std::to_string(meta.mapping_version) + "; expected " +
                    std::to_string(kOldestMappingVersion) + " to " + std::to_string(kMappingVersion) +
                    " (the mappings this reader implements)");

  meta.size_r = attrs.get_int("skylut:size_r");
  meta.size_mu = attrs.get_int("skylut:size_mu");
  if (meta.kind == TableKind::scattering) {
    meta.size_mu_s = attrs.get_int("skylut:size_mu_s");
    meta.size_nu = attrs.get_int("skylut:size_nu");
    meta.mu_s_min = attrs.get_double("skylut:mu_s_min");
    meta.altitude_min_m = attrs.get_double("skylut:altitude_min_m");
    meta.altitude_max_m = attrs.get_double("skylut:altitude_max_m");
    meta.sun_zenith_min_deg = attrs.get_double("skylut:sun_zenith_min_deg");
    meta.sun_zenith_max_deg = attrs.get_double("skylut:sun_zenith_max_deg");
    const std::string components = attrs.get_string("skylut:components");
    // One component per file (schema 2 and 3); in memory a merged table lists several.
    meta.rayleigh = components == "rayleigh";
    meta.mie = components == "mie";
    meta.multiple = components == "multiple" && meta.schema_version >= 3;
    if (meta.component_count() == 0)
      fail(where, "skylut:components: " + quote(components) + "; expected \"rayleigh\", \"mie\" or " +
                      "\"multiple\" (schema 3 only): one component per file");
    // Optional: tables baked before multiple scattering existed hold single scattering.
    if (attrs.has("skylut:multiple_scattering")) {
      meta.multiple_scattering = attrs.get_string("skylut:multiple_scattering");
      if (meta.multiple_scattering != "none" && !meta.multiple && meta.schema_version < 3)
        fail(where, "skylut:multiple_scattering: " + quote(meta.multiple_scattering) +
                        " in a schema 2 table: its Rayleigh values hold the multiple scattering folded in (divided by "
                        "the Rayleigh phase), which this reader no longer samples (schema 3 stores it in "
                        "scattering_multiple.exr); re-bake the directory with this version's `skylut bake ... "
                        "--multiple-scattering " + meta.multiple_scattering + " --out DIR`");
    }
  }
  meta.profile_json = attrs.get_string("skylut:profile");
  meta.bottom_radius_m = attrs.get_double("skylut:bottom_radius_m");
  meta.top_radius_m = attrs.get_double("skylut:top_radius_m");
  meta.atmosphere_json = attrs.get_string("skylut:atmosphere");
  meta.generator_version = attrs.get_string("skylut:generator_version");
  meta.quadrature = attrs.get_string("skylut:quadrature");
  meta.samples = attrs.get_int("skylut:samples");
  const std::string precision = attrs.get_string("skylut:precision");
  const auto p = detail::parse_precision(precision);
  if (!p) fail(where, "skylut:precision: " + quote(precision) + "; expected \"float\" or \"half\"");
  meta.precision = *p;
  const std::string row_order = attrs.get_string("skylut:row_order");
  if (row_order != kRowOrder)
    fail(where, "skylut:row_order: " + quote(row_order) + "; expected " + quote(kRowOrder));
  meta.content_hash = attrs.get_string("skylut:content_hash");
  if (!detail::is_content_hash(meta.content_hash))
    fail(where, "skylut:content_hash: " + quote(meta.content_hash) +
                    "; expected \"sha256:\" followed by 64 lowercase hex digits");

  detail::validate_metadata(meta, where);

  // The image itself: one scanline image whose size and channels agree with the sizes.
  if (header.hasTileDescription() || (header.hasType() && header.type() != Imf::SCANLINEIMAGE))
    fail(where, "image type: " + (header.hasType() ? header.type() : std::string("tiled")) +
                    "; expected a scanline image");
  const Imath::Box2i expected_window(Imath::V2i(0, 0),
                                     Imath::V2i(meta.width() - 1, meta.height() - 1));
  const Imath::Box2i& data = header.dataWindow();
  const long long data_w = static_cast<long long>(data.max.x) - data.min.x + 1;
  const long long data_h = static_cast<long long>(data.max.y) - data.min.y + 1;
  const std::string size_source =
      meta.kind == TableKind::transmittance
          ? "skylut:size_mu x skylut:size_r = " + std::to_string(meta.size_mu) + " x " +
                std::to_string(meta.size_r)
          : "(skylut:size_nu * skylut:size_mu_s) x (skylut:size_r * skylut:size_mu) = (" +
                std::to_string(meta.size_nu) + " * " + std::to_string(meta.size_mu_s) +
                ") x (" + std::to_string(meta.size_r) + " * " + std::to_string(meta.size_mu) +
                ")";
  if (data_w != meta.width() || data_h != meta.height())
    fail(where, "image size: " + std::to_string(data_w) + " x " + std::to_string(data_h) +
                    "; expected " + std::to_string(meta.width()) + " x " +
                    std::to_string(meta.height()) + " (" + size_source + ")");
  if (data != expected_window)
    fail(where, "data window: " + box_text(data) + "; expected " + box_text(expected_window));
  if (header.displayWindow() != expected_window)
    fail(where, "display window: " + box_text(header.displayWindow()) + "; expected " +
                    box_text(expected_window));
  if (header.lineOrder() != Imf::INCREASING_Y)
    fail(where, "line order: " +
                    std::string(header.lineOrder() == Imf::DECREASING_Y ? "DECREASING_Y"
                                                                        : "RANDOM_Y") +
                    "; expected INCREASING_Y (row 0 is the first scanline)");

  const std::vector<std::string> names = meta.channel_names();
  const Imf::PixelType expected_type =
      meta.precision == Precision::float16 ? Imf::HALF : Imf::FLOAT;
  const Imf::ChannelList& channels = header.channels();
  for (const std::string& name : names) {
    const Imf::Channel* channel = channels.findChannel(name);
    if (!channel)
      fail(where, "channel " + name + ": missing; expected channels " + join(names));
    if (channel->type != expected_type)
      fail(where, "channel " + name + ": " + pixel_type_name(channel->type) + "; expected " +
                      pixel_type_name(expected_type) + " (skylut:table " + to_string(meta.kind) +
                      ", skylut:precision " + to_string(meta.precision) + ")");
    if (channel->xSampling != 1 || channel->ySampling != 1)
      fail(where, "channel " + name + ": sampling " + std::to_string(channel->xSampling) + "x" +
                      std::to_string(channel->ySampling) + "; expected 1x1");
  }
  for (auto it = channels.begin(); it != channels.end(); ++it) {
    const std::string name = it.name();
    bool known = false;
    for (const std::string& n : names) known = known || n == name;
    if (!known) fail(where, "channel " + name + ": unexpected; expected only " + join(names));
  }
  return meta;
}

void check_exists(const std::filesystem::path& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status))
    fail(path, "no such file; expected a skylut table (OpenEXR)");
  if (std::filesystem::is_directory(status))
    fail(path, "is a directory; expected a skylut table (OpenEXR)");
}

// The header's structure against the file, before OpenEXR sizes buffers from it (the check
// and why: skylut/lut_formats/exr_table_reader.hpp, header_structure_problem; one copy for both readers).
void check_header_fits_file(const std::filesystem::path& path) {
  const std::string problem = exr_reader::detail::header_structure_problem(path.string());
  if (!problem.empty())
    fail(path, "not a readable OpenEXR file (" + problem +
                   "); expected a complete scanline OpenEXR image");
}

[[noreturn]] void fail_openexr(const std::filesystem::path& path, const std::exception& e) {
  fail(path, std::string("not a readable OpenEXR file (") + e.what() +
                 "); expected a complete scanline OpenEXR image");
}

Imf::Compression exr_compression(Compression c) {
  switch (c) {
    case Compression::zip: return Imf::ZIP_COMPRESSION;
    case Compression::zips: return Imf::ZIPS_COMPRESSION;
    case Compression::none: return Imf::NO_COMPRESSION;
  }
  return Imf::NO_COMPRESSION;
}

// OpenEXR compresses a file's chunks on its global thread pool; the pool is only ever grown,
// so writers that ask for fewer threads (or other users of OpenEXR) are not slowed down.
// An OpenEXR output stream into memory: the whole file is encoded before anything is written,
// so that its hash can be taken from the bytes and the file written with one write loop.
class MemoryOStream final : public Imf::OStream {
 public:
  explicit MemoryOStream(const std::string& name) : Imf::OStream(name.c_str()) {}
  void write(const char c[], int n) override {
    if (n < 0) throw std::invalid_argument("negative write size");
    const std::size_t end = position_ + static_cast<std::size_t>(n);
    if (end > bytes_.size()) bytes_.resize(end);
    std::memcpy(bytes_.data() + position_, c, static_cast<std::size_t>(n));
    position_ = end;
  }
  std::uint64_t tellp() override { return position_; }
  void seekp(std::uint64_t pos) override { position_ = static_cast<std::size_t>(pos); }
  std::vector<char>& bytes() { return bytes_; }

 private:
  std::vector<char> bytes_;
  std::size_t position_ = 0;
};

// The same bytes read back, for the header just encoded (WrittenFile::meta).
class MemoryIStream final : public Imf::IStream {
 public:
  MemoryIStream(const std::string& name, const std::vector<char>& bytes) : Imf::IStream(name.c_str()), bytes_(bytes) {}
  bool read(char c[], int n) override {
    if (n < 0 || position_ + static_cast<std::size_t>(n) > bytes_.size())
      throw std::runtime_error("read past the end of the encoded file");
    std::memcpy(c, bytes_.data() + position_, static_cast<std::size_t>(n));
    position_ += static_cast<std::size_t>(n);
    return position_ < bytes_.size();
  }
  std::uint64_t tellg() override { return position_; }
  void seekg(std::uint64_t pos) override { position_ = static_cast<std::size_t>(pos); }

 private:
  const std::vector<char>& bytes_;
  std::size_t position_ = 0;
};

// A content hash's length: "sha256:" and 64 hex digits.
const std::string kContentHashPlaceholder = "sha256:" + std::string(64, '0');

// The placeholder's occurrence in string attribute `name`'s value (the whole value for
// skylut:content_hash, a part of it for skylut:metadata_json) is overwritten with `value`.
void patch_string_attribute(std::vector<char>& bytes, const std::string& name,
                            const std::string& placeholder, const std::string& value,
                            const std::string& where) {
  if (value.size() != placeholder.size())
    fail(where, "internal: attribute value length changed while patching " + name);
  std::string key = name;
  key.push_back('\0');
  key += "string";
  key.push_back('\0');
  const auto at = std::search(bytes.begin(), bytes.end(), key.begin(), key.end());
  if (at == bytes.end() || bytes.end() - at < static_cast<std::ptrdiff_t>(key.size() + 4))
    fail(where, "internal: attribute " + name + " not found in the header");
  std::uint32_t size = 0;
  for (int i = 0; i < 4; ++i)
    size |= static_cast<std::uint32_t>(static_cast<unsigned char>(at[static_cast<std::ptrdiff_t>(key.size()) + i])) << (8 * i);
  const auto begin = at + static_cast<std::ptrdiff_t>(key.size() + 4);
  if (bytes.end() - begin < static_cast<std::ptrdiff_t>(size))
    fail(where, "internal: attribute " + name + " runs past the header");
  const auto end = begin + static_cast<std::ptrdiff_t>(size);
  const auto found = std::search(begin, end, placeholder.begin(), placeholder.end());
  if (found == end) fail(where, "internal: no placeholder in attribute " + name);
  std::copy(value.begin(), value.end(), found);
}

int writer_threads(const WriteOptions& options, const std::string& where) {
  if (options.threads < 0 || options.threads > 256)
    fail(where, "write threads: " + std::to_string(options.threads) +
                    "; expected 0 (one per hardware thread) to 256");
  const int wanted =
      options.threads > 0 ? options.threads
                          : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  static std::mutex mutex;
  const std::lock_guard<std::mutex> lock(mutex);
  if (Imf::globalThreadCount() < wanted) Imf::setGlobalThreadCount(wanted);
  return wanted;
}

}  // namespace

const char* to_string(Compression c) {
  switch (c) {
    case Compression::zip: return "zip";
    case Compression::zips: return "zips";
    case Compression::none: return "none";
  }
  return "unknown";
}

std::optional<Compression> parse_compression(std::string_view text) {
  for (const Compression c : {Compression::zip, Compression::zips, Compression::none})
    if (text == to_string(c)) return c;
  return std::nullopt;
}

std::string write_table(const std::filesystem::path& path, const Table& table,
                        const WriteOptions& options, WrittenFile* written) {
  const std::string where = path.string();
  if (table.meta.kind == TableKind::transmittance && table.meta.precision == Precision::float16)
    fail(where, "skylut:precision: half; expected float (a transmittance table is always FLOAT)");
  detail::validate_metadata(table.meta, where);
  // Always written as this schema: a table read from an older one (which held nothing this
  // schema lacks) is written as this version's.
  TableMetadata meta = table.meta;
  meta.schema_version = kSchemaVersion;
  const std::size_t count = detail::pixel_count(meta, where);
  if (table.pixels.size() != count)
    fail(where, "pixel count: " + std::to_string(table.pixels.size()) + "; expected " +
                    std::to_string(count) + " (" + std::to_string(meta.width()) + " x " +
                    std::to_string(meta.height()) + " x " + std::to_string(table.channels()) +
                    " channels)");
  detail::check_finite(meta, table.pixels.data(), where);
  if (options.compression != Compression::none && (options.zip_level < 1 || options.zip_level > 9))
    fail(where, "zip level: " + std::to_string(options.zip_level) + "; expected 1 to 9 (zlib)");
  if (table.channels() > 3)
    fail(where, "channels: " + std::to_string(table.channels()) + " (" + meta.components() +
                    "); expected at most 3 per file (plain R, G, B): write each component of a scattering "
                    "table to its own file (scattering_parts)");
  const int threads = writer_threads(options, where);
  // The pixel hash goes into the header, and hashing 27 MiB takes as long as encoding it: it
  // runs on a second thread while the file is encoded with a placeholder of the same length,
  // which is then overwritten in place (see patch_string_attribute).
  // (A std::async future waits for its thread when destroyed, also when an exception leaves.)
  std::future<std::string> hash_job =
      std::async(std::launch::async, [&table] { return content_hash(table); });

  const int width = meta.width();
  const int height = meta.height();
  const std::vector<std::string> names = meta.channel_names();
  const std::size_t nc = names.size();
  const bool half = meta.precision == Precision::float16;

  // Half values are converted here, with the same Imath::half rounding the content hash uses.
  std::vector<Imath::half> half_pixels;
  if (half) {
    half_pixels.reserve(count);
    for (const float v : table.pixels) half_pixels.emplace_back(v);
  }

  MemoryOStream encoded(where);
  encoded.bytes().reserve(count * (half ? sizeof(Imath::half) : sizeof(float)) + (1u << 16));
  try {
    Imf::Header header(width, height);
    header.lineOrder() = Imf::INCREASING_Y;
    header.compression() = exr_compression(options.compression);
    if (options.compression != Compression::none) header.zipCompressionLevel() = options.zip_level;
    const Imf::PixelType type = half ? Imf::HALF : Imf::FLOAT;
    for (const std::string& name : names) header.channels().insert(name, Imf::Channel(type));

    header.insert("skylut:schema_version", Imf::IntAttribute(meta.schema_version));
    header.insert("skylut:table", Imf::StringAttribute(to_string(meta.kind)));
    header.insert("skylut:size_r", Imf::IntAttribute(meta.size_r));
    header.insert("skylut:size_mu", Imf::IntAttribute(meta.size_mu));
    if (meta.kind == TableKind::scattering) {
      header.insert("skylut:size_mu_s", Imf::IntAttribute(meta.size_mu_s));
      header.insert("skylut:size_nu", Imf::IntAttribute(meta.size_nu));
      header.insert("skylut:mu_s_min", Imf::DoubleAttribute(meta.mu_s_min));
      header.insert("skylut:altitude_min_m", Imf::DoubleAttribute(meta.altitude_min_m));
      header.insert("skylut:altitude_max_m", Imf::DoubleAttribute(meta.altitude_top_m()));
      header.insert("skylut:sun_zenith_min_deg", Imf::DoubleAttribute(meta.sun_zenith_min_deg));
      header.insert("skylut:sun_zenith_max_deg", Imf::DoubleAttribute(meta.sun_zenith_max_deg));
      header.insert("skylut:components", Imf::StringAttribute(meta.components()));
      // Written only with multiple scattering, so single-scattering tables keep their bytes.
      if (meta.multiple_scattering != "none")
        header.insert("skylut:multiple_scattering", Imf::StringAttribute(meta.multiple_scattering));
    }
    header.insert("skylut:bottom_radius_m", Imf::DoubleAttribute(meta.bottom_radius_m));
    header.insert("skylut:top_radius_m", Imf::DoubleAttribute(meta.top_radius_m));
    header.insert("skylut:atmosphere", Imf::StringAttribute(meta.atmosphere_json));
    header.insert("skylut:mapping", Imf::StringAttribute(meta.mapping));
    header.insert("skylut:mapping_version", Imf::IntAttribute(meta.mapping_version));
    header.insert("skylut:generator_version", Imf::StringAttribute(meta.generator_version));
    header.insert("skylut:quadrature", Imf::StringAttribute(meta.quadrature));
    header.insert("skylut:samples", Imf::IntAttribute(meta.samples));
    header.insert("skylut:precision", Imf::StringAttribute(to_string(meta.precision)));
    header.insert("skylut:row_order", Imf::StringAttribute(kRowOrder));
    header.insert("skylut:profile", Imf::StringAttribute(meta.profile_json));
    header.insert("skylut:content_hash", Imf::StringAttribute(kContentHashPlaceholder));
    // Every attribute above again as one JSON string: loaders that drop double attributes
    // (three.js's EXRLoader) keep strings. Its hash is the placeholder too, patched below.
    header.insert("skylut:metadata_json",
                  Imf::StringAttribute(detail::metadata_json(meta, kContentHashPlaceholder)));

    Imf::FrameBuffer frame;
    const std::size_t value_size = half ? sizeof(Imath::half) : sizeof(float);
    // OutputFile only reads through the slice pointers.
    char* base = half ? reinterpret_cast<char*>(half_pixels.data())
                      : reinterpret_cast<char*>(const_cast<float*>(table.pixels.data()));
    for (std::size_t c = 0; c < nc; ++c)
      frame.insert(names[c], Imf::Slice(type, base + c * value_size, nc * value_size,
                                        nc * value_size * static_cast<std::size_t>(width)));
    Imf::OutputFile out(encoded, header, threads);
    out.setFrameBuffer(frame);
    out.writePixels(height);
  } catch (const std::exception& e) {
    fail(where, std::string("cannot encode the EXR file: ") + e.what());
  }
  const std::string hash = hash_job.get();
  std::vector<char>& bytes = encoded.bytes();
  patch_string_attribute(bytes, "skylut:content_hash", kContentHashPlaceholder, hash, where);
  patch_string_attribute(bytes, "skylut:metadata_json", kContentHashPlaceholder, hash, where);

  // The metadata as a reader of the file will see it (an altitude axis's top resolved, defaults
  // of absent attributes), parsed back out of the encoded header before anything is written.
  if (written) {
    try {
      MemoryIStream in(where, bytes);
      Imf::InputFile file(in);
      written->meta = metadata_from_header(file.header(), where);
    } catch (const std::exception& e) {
      fail(where, std::string("cannot read back the encoded header: ") + e.what());
    }
  }
  // The file's SHA-256 (for the manifest) is computed while the bytes go to disk and are fsynced.
  std::future<std::string> file_hash_job;
  if (written)
    file_hash_job = std::async(std::launch::async, [&bytes] {
      return detail::bytes_sha256(bytes.data(), bytes.size());
    });
  atomic_write_bytes(path, bytes.data(), bytes.size(), options.directory_sync);
  if (written) {
    written->bytes = bytes.size();
    written->sha256 = file_hash_job.get();
  }
  return hash;
}

void round_to_stored_precision(Table& table) {
  if (table.meta.precision != Precision::float16) return;
  for (float& v : table.pixels) v = static_cast<float>(Imath::half(v));
}

TableMetadata read_table_metadata(const std::filesystem::path& path) {
  check_exists(path);
  check_header_fits_file(path);
  try {
    Imf::InputFile file(path.c_str());
    return metadata_from_header(file.header(), path.string());
  } catch (const LutError&) {
    throw;
  } catch (const std::exception& e) {
    fail_openexr(path, e);
  }
}

Table read_table(const std::filesystem::path& path) {
  check_exists(path);
  check_header_fits_file(path);
  const std::string where = path.string();
  try {
    Imf::InputFile file(path.c_str());
    Table table;
    table.meta = metadata_from_header(file.header(), where);
    const TableMetadata& meta = table.meta;
    const std::vector<std::string> names = meta.channel_names();
    const std::size_t nc = names.size();
    const std::size_t width = static_cast<std::size_t>(meta.width());
    table.pixels.assign(detail::pixel_count(meta, where), 0.0f);
    // HALF channels are converted to float exactly; the hash below rounds back to the same bits.
    Imf::FrameBuffer frame;
    char* base = reinterpret_cast<char*>(table.pixels.data());
    for (std::size_t c = 0; c < nc; ++c)
      frame.insert(names[c], Imf::Slice(Imf::FLOAT, base + c * sizeof(float),
                                        nc * sizeof(float), nc * sizeof(float) * width));
    file.setFrameBuffer(frame);
    file.readPixels(0, meta.height() - 1);

    detail::check_finite(meta, table.pixels.data(), where);
    const std::string actual = content_hash(table);
    if (actual != meta.content_hash)
      fail(where, "skylut:content_hash: " + meta.content_hash + "; expected " + actual +
                      " (the hash of the pixel data: the pixels were modified or damaged)");
    return table;
  } catch (const LutError&) {
    throw;
  } catch (const std::exception& e) {
    fail_openexr(path, e);
  }
}

}  // namespace skylut::lut_formats
