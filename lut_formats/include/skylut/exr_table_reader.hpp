// Header-only reader of skylut table files (docs/lut_format.md, schema 1) for engines that want
// the tables with OpenEXR alone: no skylut library, no OpenCL, OIIO, OpenSSL or GPU code.
// Include it in one translation unit and link OpenEXR (CMake: OpenEXR::OpenEXR).
//
// It checks what a loader must (docs/lut_format.md "Versioning rule"): schema and mapping
// versions, table kind, sizes against the image, the channels, finiteness. It does not verify
// skylut:content_hash (that needs SHA-256: skylut::lut::read_table does it, and
// `skylut check DIR` validates a whole directory). Errors throw std::runtime_error whose
// message names the file and the attribute, channel or texel at fault.
#pragma once

#include <cmath>
#include <cstddef>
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

namespace skylut::exr_reader {

inline constexpr int kSchemaVersion = 1;          // = skylut::lut::kSchemaVersion
inline constexpr const char* kMapping = "skylut-bruneton-split-horizon";
inline constexpr int kMappingVersion = 2;         // = skylut::lut::kMappingVersion

struct TableFile {
  std::string table;                  // "transmittance" or "scattering"
  int size_r = 0, size_mu = 0;        // both tables
  int size_mu_s = 0, size_nu = 0;     // scattering only
  double mu_s_min = 0.0;              // scattering only (informational since mapping 2)
  double bottom_radius_m = 0.0, top_radius_m = 0.0;
  std::string atmosphere_json;        // the full atmosphere (docs/atmosphere_format.md)
  int width = 0, height = 0;          // image size: see docs/lut_format.md for the packing
  std::vector<std::string> channels;  // in spec order
  // width * height * channels floats, row 0 (first scanline) first, channels interleaved in
  // `channels` order: optical depth (transmittance) or ln(S H / d) (scattering).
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

}  // namespace detail

// Reads and checks one table file (transmittance.exr or scattering.exr).
inline TableFile read_table_file(const std::string& path) {
  using detail::fail;
  TableFile t;
  try {
    Imf::InputFile file(path.c_str());
    const Imf::Header& h = file.header();
    const int schema = detail::int_attr(h, path, "skylut:schema_version");
    if (schema != kSchemaVersion)
      fail(path, "skylut:schema_version = " + std::to_string(schema) + "; this reader implements " +
                     std::to_string(kSchemaVersion));
    const std::string mapping = detail::string_attr(h, path, "skylut:mapping");
    const int mapping_version = detail::int_attr(h, path, "skylut:mapping_version");
    if (mapping != kMapping || mapping_version != kMappingVersion)
      fail(path, "skylut:mapping = \"" + mapping + "\" version " + std::to_string(mapping_version) +
                     "; this reader implements \"" + kMapping + "\" version " + std::to_string(kMappingVersion));
    t.table = detail::string_attr(h, path, "skylut:table");
    t.size_r = detail::int_attr(h, path, "skylut:size_r");
    t.size_mu = detail::int_attr(h, path, "skylut:size_mu");
    t.bottom_radius_m = detail::double_attr(h, path, "skylut:bottom_radius_m");
    t.top_radius_m = detail::double_attr(h, path, "skylut:top_radius_m");
    t.atmosphere_json = detail::string_attr(h, path, "skylut:atmosphere");
    const std::string row_order = detail::string_attr(h, path, "skylut:row_order");
    if (row_order != "first-scanline-is-row-0")
      fail(path, "skylut:row_order = \"" + row_order + "\"; expected \"first-scanline-is-row-0\"");
    if (t.size_r < 2 || t.size_mu < 4 || t.size_mu % 2 != 0)
      fail(path, "skylut:size_r = " + std::to_string(t.size_r) + ", skylut:size_mu = " +
                     std::to_string(t.size_mu) + "; expected size_r >= 2 and an even size_mu >= 4");
    if (t.table == "transmittance") {
      t.width = t.size_mu;
      t.height = t.size_r;
      t.channels = {"optical_depth.R", "optical_depth.G", "optical_depth.B"};
    } else if (t.table == "scattering") {
      t.size_mu_s = detail::int_attr(h, path, "skylut:size_mu_s");
      t.size_nu = detail::int_attr(h, path, "skylut:size_nu");
      t.mu_s_min = detail::double_attr(h, path, "skylut:mu_s_min");
      if (t.size_mu_s < 2 || t.size_nu < 2)
        fail(path, "skylut:size_mu_s = " + std::to_string(t.size_mu_s) + ", skylut:size_nu = " +
                       std::to_string(t.size_nu) + "; expected >= 2 each");
      t.width = t.size_nu * t.size_mu_s;
      t.height = t.size_r * t.size_mu;
      t.channels = {"rayleigh.R", "rayleigh.G", "rayleigh.B", "mie.R", "mie.G", "mie.B"};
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

}  // namespace skylut::exr_reader
