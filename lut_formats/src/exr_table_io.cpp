// write_table / read_table / read_table_metadata: the OpenEXR side of docs/lut_format.md.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <exception>
#include <fstream>
#include <string>
#include <vector>

#include <Imath/half.h>
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfDoubleAttribute.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfIntAttribute.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfPartType.h>
#include <OpenEXR/ImfStringAttribute.h>

#include "lut_internal.hpp"

namespace skylut::lut {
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
  if (meta.schema_version != kSchemaVersion)
    fail(where, "skylut:schema_version: " + std::to_string(meta.schema_version) +
                    "; expected " + std::to_string(kSchemaVersion) +
                    " (the schema this reader implements)");
  const std::string table = attrs.get_string("skylut:table");
  const auto kind = detail::parse_table_kind(table);
  if (!kind)
    fail(where, "skylut:table: " + quote(table) + "; expected \"transmittance\" or \"scattering\"");
  meta.kind = *kind;
  meta.mapping = attrs.get_string("skylut:mapping");
  if (meta.mapping != kMappingId)
    fail(where, "skylut:mapping: " + quote(meta.mapping) + "; expected " + quote(kMappingId));
  meta.mapping_version = attrs.get_int("skylut:mapping_version");
  if (meta.mapping_version != kMappingVersion)
    fail(where, "skylut:mapping_version: " + std::to_string(meta.mapping_version) +
                    "; expected " + std::to_string(kMappingVersion));

  meta.size_r = attrs.get_int("skylut:size_r");
  meta.size_mu = attrs.get_int("skylut:size_mu");
  if (meta.kind == TableKind::scattering) {
    meta.size_mu_s = attrs.get_int("skylut:size_mu_s");
    meta.size_nu = attrs.get_int("skylut:size_nu");
    meta.mu_s_min = attrs.get_double("skylut:mu_s_min");
  }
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

// OpenEXR 3.1 sizes buffers from the header before anything can check it: a string attribute
// that claims 2 GB is resized to 2 GB, an attribute of unknown type gets a buffer of its
// claimed size, a data window of 2^31 lines an offset table of as many entries, a wide one line
// buffers of its width (found by fuzz/fuzz_exr_table.cpp: 1.3-2 KB files took 2 GB). And it
// reads a known type by its own length, not the declared one, so a declared size that
// disagrees makes it read the following attributes from other bytes. So the header's
// structure is checked against the file first: every attribute's declared size must be its
// type's (OpenEXR 3.1's types: fixed sizes, a channel list ending exactly there, a preview of
// 8 + 4 w h bytes, string-vector lengths inside it) and fit in the file, and so must the
// line-offset table and the pixel data that the header implies (at deflate's best ratio,
// 1032:1, for ZIP; the format allows only ZIP or no compression, docs/lut_format.md). A file
// that OpenEXR itself writes always passes.
void check_header_fits_file(const std::filesystem::path& path) {
  std::error_code ec;
  const std::uintmax_t file_size = std::filesystem::file_size(path, ec);
  std::ifstream in(path, std::ios::binary);
  if (ec || !in) return;  // unreadable: OpenEXR reports it
  std::uintmax_t pos = 0;
  auto bad = [&](const std::string& what) {
    fail(path, "not a readable OpenEXR file (" + what +
                   "); expected a complete scanline OpenEXR image");
  };
  auto read = [&](void* dst, std::uintmax_t n) {
    if (pos + n > file_size || !in.read(static_cast<char*>(dst), static_cast<std::streamsize>(n)))
      bad("the header ends early");
    pos += n;
  };
  auto read_i32 = [&] {
    unsigned char b[4];
    read(b, 4);
    return static_cast<std::int32_t>(std::uint32_t(b[0]) | std::uint32_t(b[1]) << 8 |
                                     std::uint32_t(b[2]) << 16 | std::uint32_t(b[3]) << 24);
  };
  auto read_name = [&] {
    std::string name;
    for (char ch = 0;;) {
      read(&ch, 1);
      if (ch == '\0') return name;
      if (name.size() == 255) bad("a header name longer than 255 bytes");
      name += ch;
    }
  };
  if (read_i32() != 20000630) return;  // not OpenEXR: OpenEXR reports it
  const std::int32_t version = read_i32();
  if ((version & 0xff) != 2 || (version & 0x1a00) != 0)  // tiled, deep or multi-part
    bad("version field " + std::to_string(version) + ": not a single-part scanline image");
  static const std::pair<const char*, int> fixed_sizes[] = {
      {"box2i", 16},  {"box2f", 16}, {"chromaticities", 32}, {"compression", 1}, {"double", 8},
      {"envmap", 1},  {"float", 4},  {"int", 4},             {"keycode", 28},    {"lineOrder", 1},
      {"m33f", 36},   {"m33d", 72},  {"m44f", 64},           {"m44d", 128},      {"rational", 8},
      {"tiledesc", 9}, {"timecode", 8}, {"v2i", 8},          {"v2f", 8},         {"v2d", 16},
      {"v3i", 12},    {"v3f", 12},   {"v3d", 24},            {"deepImageState", 1}};
  long long width = -1, lines = -1, bytes_per_pixel = 0;
  int compression = -1;
  for (std::string name = read_name(); !name.empty(); name = read_name()) {
    const std::string type = read_name();
    const std::int32_t size = read_i32();
    const std::string what = "attribute " + quote(name) + " of type " + quote(type);
    if (size < 0 || pos + std::uintmax_t(size) > file_size)
      bad("attribute " + quote(name) + " claims " + std::to_string(size) +
          " bytes, beyond the end of the " + std::to_string(file_size) + "-byte file");
    const std::uintmax_t end = pos + std::uintmax_t(size);
    for (const auto& [t, n] : fixed_sizes)
      if (type == t && size != n)
        bad(what + " has size " + std::to_string(size) + "; expected " + std::to_string(n));
    if (name == "dataWindow" && type == "box2i") {
      const long long x0 = read_i32(), y0 = read_i32(), x1 = read_i32(), y1 = read_i32();
      width = x1 - x0 + 1;
      lines = y1 - y0 + 1;
    } else if (name == "compression" && type == "compression") {
      unsigned char c = 0;
      read(&c, 1);
      compression = c;
    } else if (type == "chlist") {
      for (std::string channel = read_name(); !channel.empty(); channel = read_name()) {
        const std::int32_t pixel_type = read_i32();
        unsigned char skip[4];
        read(skip, 4);
        (void)read_i32();  // x and y sampling
        (void)read_i32();
        bytes_per_pixel += pixel_type == 1 ? 2 : 4;  // HALF, else UINT or FLOAT
        if (pos > end) break;
      }
      if (pos != end)
        bad(what + " has size " + std::to_string(size) + "; its channels take " +
            std::to_string(pos - (end - std::uintmax_t(size))));
    } else if (type == "preview") {
      const std::uint32_t w = std::uint32_t(read_i32()), h = std::uint32_t(read_i32());
      const std::uintmax_t takes = 8 + 4 * std::uintmax_t(w) * h;
      if (takes != std::uintmax_t(size))
        bad(what + " has size " + std::to_string(size) + "; a " + std::to_string(w) + " x " +
            std::to_string(h) + " preview takes " + std::to_string(takes));
    } else if (type == "stringvector") {
      while (pos < end) {
        const std::int32_t n = read_i32();
        if (n < 0 || pos + std::uintmax_t(n) > end)
          bad(what + ": a string of " + std::to_string(n) + " bytes overruns the attribute");
        in.seekg(static_cast<std::streamoff>(pos + std::uintmax_t(n)));
        pos += std::uintmax_t(n);
      }
    }
    if (pos > end) bad(what + " overruns its size");
    in.seekg(static_cast<std::streamoff>(end));
    pos = end;
  }
  if (width <= 0 || lines <= 0) return;  // OpenEXR reports a missing or empty data window
  // Lines per chunk (OpenEXR's): none and ZIPS 1, ZIP 16; the other compressions are not the
  // format's, and no bound on their ratio would hold.
  if (compression != 0 && compression != 2 && compression != 3)
    bad("compression " + std::to_string(compression) + "; expected ZIP or none (docs/lut_format.md)");
  const long long per_chunk = compression == 3 ? 16 : 1;
  const long long chunks = (lines + per_chunk - 1) / per_chunk;
  const double pixel_bytes = double(width) * double(lines) * double(bytes_per_pixel);
  const double least =
      double(pos) + 8.0 * double(chunks) + pixel_bytes / (compression == 0 ? 1.0 : 1032.0);
  if (least > double(file_size))
    bad("a " + std::to_string(width) + " x " + std::to_string(lines) + " image needs at least " +
        detail::format_number(std::ceil(least)) + " bytes; the file has " + std::to_string(file_size));
}

[[noreturn]] void fail_openexr(const std::filesystem::path& path, const std::exception& e) {
  fail(path, std::string("not a readable OpenEXR file (") + e.what() +
                 "); expected a complete scanline OpenEXR image");
}

}  // namespace

std::string write_table(const std::filesystem::path& path, const Table& table,
                        const WriteOptions& options) {
  const std::string where = path.string();
  const TableMetadata& meta = table.meta;
  if (meta.kind == TableKind::transmittance && meta.precision == Precision::float16)
    fail(where, "skylut:precision: half; expected float (a transmittance table is always FLOAT)");
  detail::validate_metadata(meta, where);
  const std::size_t count = detail::pixel_count(meta, where);
  if (table.pixels.size() != count)
    fail(where, "pixel count: " + std::to_string(table.pixels.size()) + "; expected " +
                    std::to_string(count) + " (" + std::to_string(meta.width()) + " x " +
                    std::to_string(meta.height()) + " x " + std::to_string(table.channels()) +
                    " channels)");
  detail::check_finite(meta, table.pixels.data(), where);
  const std::string hash = content_hash(table);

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

  detail::atomic_write(path, [&](const std::filesystem::path& temporary) {
    Imf::Header header(width, height);
    header.lineOrder() = Imf::INCREASING_Y;
    header.compression() =
        options.compression == Compression::zip ? Imf::ZIP_COMPRESSION : Imf::NO_COMPRESSION;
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
    header.insert("skylut:content_hash", Imf::StringAttribute(hash));

    Imf::FrameBuffer frame;
    const std::size_t value_size = half ? sizeof(Imath::half) : sizeof(float);
    // OutputFile only reads through the slice pointers.
    char* base = half ? reinterpret_cast<char*>(half_pixels.data())
                      : reinterpret_cast<char*>(const_cast<float*>(table.pixels.data()));
    for (std::size_t c = 0; c < nc; ++c)
      frame.insert(names[c], Imf::Slice(type, base + c * value_size, nc * value_size,
                                        nc * value_size * static_cast<std::size_t>(width)));
    Imf::OutputFile out(temporary.c_str(), header);
    out.setFrameBuffer(frame);
    out.writePixels(height);
  });
  return hash;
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

}  // namespace skylut::lut
