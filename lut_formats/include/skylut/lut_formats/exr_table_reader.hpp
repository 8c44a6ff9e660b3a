// Header-only reader of skylut table files (docs/lut_format.md, schema 3; schema 2 files without
// multiple scattering too) for engines that want
// the tables with OpenEXR alone: no skylut library, no OpenCL, OIIO, OpenSSL or GPU code.
// Include it in one translation unit and link OpenEXR (CMake: OpenEXR::OpenEXR).
//
// It checks what a loader must (docs/lut_format.md "Versioning rule"): schema and mapping
// versions, table kind, sizes against the image, the channels, finiteness. It does not verify
// skylut:content_hash (that needs SHA-256: skylut::lut_formats::read_table does it, and
// `skylut check DIR` validates a whole directory). Errors throw std::runtime_error whose
// message names the file and the attribute, channel or texel at fault.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <utility>
#include <stdexcept>
#include <string>
#include <vector>

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfDoubleAttribute.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfIntAttribute.h>
#include <OpenEXR/ImfStringAttribute.h>

namespace skylut::lut_formats::exr_reader {

inline constexpr int kSchemaVersion = 3;          // = skylut::lut_formats::kSchemaVersion
inline constexpr int kOldestSchemaVersion = 2;    // = skylut::lut_formats::kOldestSchemaVersion
inline constexpr const char* kMapping = "skylut-bruneton-split-horizon";
inline constexpr int kMappingVersion = 4;         // = skylut::lut_formats::kMappingVersion
inline constexpr int kOldestMappingVersion = 3;   // = skylut::lut_formats::kOldestMappingVersion
// Largest size of one axis this reader accepts: 2^15 keeps width and height (products of two
// axes) below 2^30 in int; real tables use at most a few hundred texels per axis.
inline constexpr int kMaxAxisSize = 1 << 15;

struct TableFile {
  std::string table;                  // "transmittance" or "scattering"
  int size_r = 0, size_mu = 0;        // both tables
  int size_mu_s = 0, size_nu = 0;     // scattering only
  double mu_s_min = 0.0;              // scattering only (informational since mapping 2)
  // Scattering only (mapping 3, docs/lut_format.md "Domain"): the altitude and sun-zenith
  // ranges of the table (min == max: one texel on that axis) and the components stored.
  double altitude_min_m = 0.0, altitude_max_m = 0.0;
  double sun_zenith_min_deg = 0.0, sun_zenith_max_deg = 180.0;
  bool rayleigh = true, mie = true;
  // The multiple-scattering file (scattering_multiple.exr, schema 3): orders >= 2 with their
  // phases applied, added without a phase function; `multiple_scattering` names the method
  // ("approx" or "orders"; "none" for the other files).
  bool multiple = false;
  std::string multiple_scattering = "none";
  std::string profile_json;           // the scene profile that baked it ("" none)
  double bottom_radius_m = 0.0, top_radius_m = 0.0;
  std::string atmosphere_json;        // the full atmosphere (docs/atmosphere_format.md)
  int width = 0, height = 0;          // image size: see docs/lut_format.md for the packing
  std::vector<std::string> channels;  // R, G, B (one table or component per file)
  // width * height * channels floats, row 0 (first scanline) first, channels interleaved in
  // `channels` order: optical depth (transmittance) or ln(S H / d) of the file's one scattering
  // component (scattering_rayleigh.exr / _mie.exr / _multiple.exr: `rayleigh`, `mie` or
  // `multiple` says which).
  std::vector<float> pixels;
};

namespace detail {

[[noreturn]] inline void fail(const std::string& path, const std::string& what) {
  throw std::runtime_error(path + ": " + what);
}

template <class Attr>
const Attr& attribute(const Imf::Header& h, const std::string& path, const char* name, const char* type) {
  const Attr* a = h.findTypedAttribute<Attr>(name);
  if (!a) fail(path, std::string(name) + ": missing or not of type " + type);
  return *a;
}

inline int int_attr(const Imf::Header& h, const std::string& path, const char* name) {
  return attribute<Imf::IntAttribute>(h, path, name, "int").value();
}
inline double double_attr(const Imf::Header& h, const std::string& path, const char* name) {
  return attribute<Imf::DoubleAttribute>(h, path, name, "double").value();
}
inline std::string string_attr(const Imf::Header& h, const std::string& path, const char* name) {
  return attribute<Imf::StringAttribute>(h, path, name, "string").value();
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
// Returns "" when the structure is sound (or the file is not OpenEXR at all, which OpenEXR
// itself then reports), else what is wrong.
inline std::string header_structure_problem(const std::string& path) {
  struct Problem {
    std::string what;
  };
  auto quoted = [](const std::string& s) { return "\"" + s + "\""; };
  try {
    std::ifstream in(path, std::ios::binary | std::ios::ate);
    const std::streamoff end_of_file = in ? static_cast<std::streamoff>(in.tellg()) : -1;
    if (end_of_file < 0) return {};  // unreadable or not a file: OpenEXR reports it
    const std::uintmax_t file_size = static_cast<std::uintmax_t>(end_of_file);
    in.seekg(0);
    std::uintmax_t pos = 0;
    auto bad = [](const std::string& what) { throw Problem{what}; };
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
    if (read_i32() != 20000630) return {};  // not OpenEXR: OpenEXR reports it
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
      const std::string what = "attribute " + quoted(name) + " of type " + quoted(type);
      if (size < 0 || pos + std::uintmax_t(size) > file_size)
        bad("attribute " + quoted(name) + " claims " + std::to_string(size) +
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
    if (width <= 0 || lines <= 0) return {};  // OpenEXR reports a missing or empty data window
    // Lines per chunk (OpenEXR's): none and ZIPS 1, ZIP 16; the other compressions are not the
    // format's, and no bound on their ratio would hold.
    if (compression != 0 && compression != 2 && compression != 3)
      bad("compression " + std::to_string(compression) + "; expected ZIP or none (docs/lut_format.md)");
    const long long per_chunk = compression == 3 ? 16 : 1;
    const long long chunks = (lines + per_chunk - 1) / per_chunk;
    const double pixel_bytes = double(width) * double(lines) * double(bytes_per_pixel);
    const double least =
        double(pos) + 8.0 * double(chunks) + pixel_bytes / (compression == 0 ? 1.0 : 1032.0);
    if (least > double(file_size)) {
      // %.0f: the bound may exceed every integer type (a converted 3.9e19 was the fuzzer's
      // finding, fuzz/regressions/exr_table/ub_image_bytes_beyond_unsigned_long_long.exr).
      char needed[64];
      std::snprintf(needed, sizeof needed, "%.0f", std::ceil(least));
      bad("a " + std::to_string(width) + " x " + std::to_string(lines) + " image needs at least " + needed +
          " bytes; the file has " + std::to_string(file_size));
    }
    return {};
  } catch (const Problem& p) {
    return p.what;
  }
}

}  // namespace detail

// Reads and checks one table file (transmittance.exr, scattering_rayleigh.exr,
// scattering_mie.exr or scattering_multiple.exr). Channels are looked up by name (OpenEXR stores them sorted: B, G, R).
inline TableFile read_table_file(const std::string& path) {
  using detail::fail;
  TableFile t;
  // Before OpenEXR sizes any buffer from the header (see header_structure_problem).
  if (const std::string problem = detail::header_structure_problem(path); !problem.empty())
    fail(path, "not a readable OpenEXR table: " + problem);
  try {
    Imf::InputFile file(path.c_str());
    const Imf::Header& h = file.header();
    const int schema = detail::int_attr(h, path, "skylut:schema_version");
    if (schema == 1)
      fail(path, "skylut:schema_version = 1 (the previous layout: layered channels, Rayleigh and Mie in one "
                 "file); this reader implements 2 and 3 (plain R, G, B): re-bake with this version's `skylut bake`");
    if (schema < kOldestSchemaVersion || schema > kSchemaVersion)
      fail(path, "skylut:schema_version = " + std::to_string(schema) + "; this reader implements " +
                     std::to_string(kOldestSchemaVersion) + " to " + std::to_string(kSchemaVersion));
    const std::string mapping = detail::string_attr(h, path, "skylut:mapping");
    const int mapping_version = detail::int_attr(h, path, "skylut:mapping_version");
    if (mapping != kMapping || mapping_version < kOldestMappingVersion || mapping_version > kMappingVersion)
      fail(path, "skylut:mapping = \"" + mapping + "\" version " + std::to_string(mapping_version) +
                     "; this reader implements \"" + kMapping + "\" versions " +
                     std::to_string(kOldestMappingVersion) + " to " + std::to_string(kMappingVersion));
    t.table = detail::string_attr(h, path, "skylut:table");
    t.size_r = detail::int_attr(h, path, "skylut:size_r");
    t.size_mu = detail::int_attr(h, path, "skylut:size_mu");
    t.bottom_radius_m = detail::double_attr(h, path, "skylut:bottom_radius_m");
    t.top_radius_m = detail::double_attr(h, path, "skylut:top_radius_m");
    t.atmosphere_json = detail::string_attr(h, path, "skylut:atmosphere");
    const std::string row_order = detail::string_attr(h, path, "skylut:row_order");
    if (row_order != "first-scanline-is-row-0")
      fail(path, "skylut:row_order = \"" + row_order + "\"; expected \"first-scanline-is-row-0\"");
    // Upper bounds keep every product below in int (the image must also fit in the file).
    t.profile_json = detail::string_attr(h, path, "skylut:profile");
    if (t.size_r < 1 || t.size_mu < 4 || t.size_mu % 2 != 0 || t.size_r > kMaxAxisSize ||
        t.size_mu > kMaxAxisSize)
      fail(path, "skylut:size_r = " + std::to_string(t.size_r) + ", skylut:size_mu = " +
                     std::to_string(t.size_mu) + "; expected size_r in [1, " +
                     std::to_string(kMaxAxisSize) + "] and an even size_mu in [4, " +
                     std::to_string(kMaxAxisSize) + "]");
    if (t.table == "transmittance") {
      if (t.size_r < 2)
        fail(path, "skylut:size_r = " + std::to_string(t.size_r) + "; a transmittance table has >= 2 altitudes");
      t.width = t.size_mu;
      t.height = t.size_r;
      t.channels = {"R", "G", "B"};
    } else if (t.table == "scattering") {
      t.size_mu_s = detail::int_attr(h, path, "skylut:size_mu_s");
      t.size_nu = detail::int_attr(h, path, "skylut:size_nu");
      t.mu_s_min = detail::double_attr(h, path, "skylut:mu_s_min");
      if (t.size_mu_s < 1 || t.size_nu < 2 || t.size_mu_s > kMaxAxisSize || t.size_nu > kMaxAxisSize)
        fail(path, "skylut:size_mu_s = " + std::to_string(t.size_mu_s) + ", skylut:size_nu = " +
                       std::to_string(t.size_nu) + "; expected size_mu_s in [1, " +
                       std::to_string(kMaxAxisSize) + "], size_nu in [2, " + std::to_string(kMaxAxisSize) + "]");
      t.altitude_min_m = detail::double_attr(h, path, "skylut:altitude_min_m");
      t.altitude_max_m = detail::double_attr(h, path, "skylut:altitude_max_m");
      t.sun_zenith_min_deg = detail::double_attr(h, path, "skylut:sun_zenith_min_deg");
      t.sun_zenith_max_deg = detail::double_attr(h, path, "skylut:sun_zenith_max_deg");
      if ((t.size_r == 1) != (t.altitude_min_m == t.altitude_max_m) ||
          (t.size_mu_s == 1) != (t.sun_zenith_min_deg == t.sun_zenith_max_deg))
        fail(path, "skylut:size_r / skylut:size_mu_s: an axis has one texel exactly when its range "
                   "(skylut:altitude_*_m, skylut:sun_zenith_*_deg) is one value");
      const std::string components = detail::string_attr(h, path, "skylut:components");
      t.rayleigh = components == "rayleigh";
      t.mie = components == "mie";
      t.multiple = components == "multiple" && schema >= 3;
      if (!t.rayleigh && !t.mie && !t.multiple)
        fail(path, "skylut:components = \"" + components +
                       "\"; expected \"rayleigh\", \"mie\" or \"multiple\" (one component per file)");
      if (const auto* m = h.findTypedAttribute<Imf::StringAttribute>("skylut:multiple_scattering"))
        t.multiple_scattering = m->value();
      if (t.multiple != (t.multiple_scattering != "none"))
        fail(path, "skylut:multiple_scattering = \"" + t.multiple_scattering + "\" with skylut:components = \"" +
                       components + "\"" +
                       (schema < 3 ? ": a schema 2 table with multiple scattering folded into its Rayleigh values, "
                                     "which this reader does not sample; re-bake with this version's `skylut bake`"
                                   : "; expected a method exactly in scattering_multiple.exr"));
      if (t.multiple && mapping_version < 4)
        fail(path, "skylut:mapping_version = " + std::to_string(mapping_version) +
                       " in a multiple-scattering table (its view axis changed in version 4); re-bake with this "
                       "version's `skylut bake`");
      t.width = t.size_nu * t.size_mu_s;
      t.height = t.size_r * t.size_mu;
      t.channels = {"R", "G", "B"};
    } else {
      fail(path, "skylut:table = \"" + t.table + "\"; expected \"transmittance\" or \"scattering\"");
    }
    const Imath::Box2i dw = h.dataWindow();
    const int w = dw.max.x - dw.min.x + 1, ht = dw.max.y - dw.min.y + 1;
    if (dw.min.x != 0 || dw.min.y != 0 || w != t.width || ht != t.height)
      fail(path, "data window " + std::to_string(w) + " x " + std::to_string(ht) + " at (" +
                     std::to_string(dw.min.x) + ", " + std::to_string(dw.min.y) + "); the sizes give " +
                     std::to_string(t.width) + " x " + std::to_string(t.height) + " at (0, 0)");
    const std::size_t nc = t.channels.size();
    t.pixels.assign(static_cast<std::size_t>(t.width) * static_cast<std::size_t>(t.height) * nc, 0.0f);
    Imf::FrameBuffer fb;
    for (std::size_t c = 0; c < nc; ++c) {
      if (!h.channels().findChannel(t.channels[c]))
        fail(path, "channel " + t.channels[c] + ": missing");
      // FLOAT slices: OpenEXR converts a HALF scattering table to float on read.
      fb.insert(t.channels[c], Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(t.pixels.data() + c),
                                          sizeof(float) * nc, sizeof(float) * nc * t.width));
    }
    file.setFrameBuffer(fb);
    file.readPixels(0, t.height - 1);
  } catch (const std::runtime_error&) {
    throw;
  } catch (const std::exception& e) {  // OpenEXR's own: not an EXR, truncated, ...
    fail(path, std::string("not a readable OpenEXR table: ") + e.what());
  }
  for (std::size_t i = 0; i < t.pixels.size(); ++i)
    if (!std::isfinite(t.pixels[i])) {
      const std::size_t nc = t.channels.size(), texel = i / nc;
      fail(path, "texel (" + std::to_string(texel % static_cast<std::size_t>(t.width)) + ", " +
                     std::to_string(texel / static_cast<std::size_t>(t.width)) + ") channel " +
                     t.channels[i % nc] + " is not finite");
    }
  return t;
}

}  // namespace skylut::lut_formats::exr_reader
