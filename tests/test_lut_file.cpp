// Table files and baked directories (docs/lut_format.md): round trips, byte reproducibility,
// rejection of damaged or foreign files, atomic writes, the manifest and `check`.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include <sys/stat.h>
#include <unistd.h>

#include <Imath/half.h>
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfDoubleAttribute.h>
#include <OpenEXR/ImfFloatAttribute.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfIntAttribute.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStringAttribute.h>
#include <nlohmann/json.hpp>

#include "skylut/atmosphere/atmosphere.hpp"
#include "skylut/atmosphere/text_file.hpp"
#include "skylut/lut_formats/exr_table_reader.hpp"
#include "skylut/lut_formats/lut_file.hpp"

namespace {

namespace fs = std::filesystem;
using namespace skylut::lut_formats;
using Json = nlohmann::ordered_json;

// --- helpers ---------------------------------------------------------------------------------

std::string read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void write_bytes(const fs::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

std::vector<std::string> directory_entries(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// A distinct, finite value for every (x, y, channel): a swapped axis, flipped row order or
// permuted channel changes what comes back.
float pattern(int x, int y, int c) {
  return static_cast<float>((y * 1000 + x * 10 + c + 1) * 1e-5);
}

const std::string& earth_json() {
  static const std::string json = skylut::atmosphere::atmosphere_to_json(skylut::atmosphere::preset_atmosphere("earth"));
  return json;
}

TableMetadata base_meta(TableKind kind) {
  const skylut::atmosphere::Atmosphere a = skylut::atmosphere::preset_atmosphere("earth");
  TableMetadata m;
  m.kind = kind;
  m.bottom_radius_m = a.bottom_radius_m;
  m.top_radius_m = a.top_radius_m;
  m.atmosphere_json = earth_json();
  m.generator_version = "0.1.0";
  m.quadrature = "gauss-legendre-8-geometric";
  if (kind == TableKind::transmittance) {
    m.size_r = 5;   // height
    m.size_mu = 8;  // width (even: sky and ground halves)
    m.samples = 96;
  } else {
    m.size_r = 3;
    m.size_mu = 4;    // height = 12
    m.size_mu_s = 5;
    m.size_nu = 2;    // width = 10
    m.mu_s_min = -0.25;
    m.samples = 48;
    m.mie = false;  // one component: what one file holds (schema 2)
  }
  return m;
}

// A table of `meta` with texel values f(x, y, channel).
Table table_of(const TableMetadata& meta, const std::function<float(int, int, int)>& f = pattern) {
  Table t;
  t.meta = meta;
  const int w = t.meta.width(), h = t.meta.height(), nc = t.channels();
  t.pixels.resize(static_cast<std::size_t>(w) * h * nc);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < nc; ++c)
        t.pixels[(static_cast<std::size_t>(y) * w + x) * nc + c] = f(x, y, c);
  return t;
}

Table make_table(TableKind kind, Precision precision = Precision::float32,
                 const std::function<float(int, int, int)>& f = pattern) {
  TableMetadata meta = base_meta(kind);
  meta.precision = precision;
  return table_of(meta, f);
}

// A scattering table with both components in memory (six channels, rayleigh.R .. mie.B), as a
// bake holds it before scattering_parts.
Table both_components_table() {
  TableMetadata meta = base_meta(TableKind::scattering);
  meta.mie = true;
  return table_of(meta);
}

// An EXR file as OpenEXR sees it, for rewriting files behind write_table's back.
struct RawExr {
  Imf::Header header;
  std::map<std::string, std::vector<float>> channels;  // row-major, one vector per channel
  int width = 0;
  int height = 0;
};

RawExr read_raw(const fs::path& path) {
  Imf::InputFile in(path.c_str());
  RawExr raw;
  raw.header = in.header();
  const Imath::Box2i dw = in.header().dataWindow();
  raw.width = dw.max.x - dw.min.x + 1;
  raw.height = dw.max.y - dw.min.y + 1;
  Imf::FrameBuffer fb;
  for (auto it = in.header().channels().begin(); it != in.header().channels().end(); ++it) {
    auto& v = raw.channels[it.name()];
    v.assign(static_cast<std::size_t>(raw.width) * raw.height, 0.0f);
    fb.insert(it.name(), Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(v.data()), sizeof(float),
                                    sizeof(float) * static_cast<std::size_t>(raw.width)));
  }
  in.setFrameBuffer(fb);
  in.readPixels(dw.min.y, dw.max.y);
  return raw;
}

// Writes `raw` with the channel list of its header, each channel as the type the header gives
// it; channels without data in `raw.channels` are zero.
void write_raw(const fs::path& path, RawExr raw) {
  Imf::FrameBuffer fb;
  std::map<std::string, std::vector<Imath::half>> halves;
  const std::size_t n = static_cast<std::size_t>(raw.width) * raw.height;
  for (auto it = raw.header.channels().begin(); it != raw.header.channels().end(); ++it) {
    auto& v = raw.channels[it.name()];
    v.resize(n, 0.0f);
    if (it.channel().type == Imf::HALF) {
      auto& h = halves[it.name()];
      for (const float x : v) h.emplace_back(x);
      fb.insert(it.name(), Imf::Slice(Imf::HALF, reinterpret_cast<char*>(h.data()),
                                      sizeof(Imath::half),
                                      sizeof(Imath::half) * static_cast<std::size_t>(raw.width)));
    } else {
      fb.insert(it.name(), Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(v.data()),
                                      sizeof(float),
                                      sizeof(float) * static_cast<std::size_t>(raw.width)));
    }
  }
  Imf::OutputFile out(path.c_str(), raw.header);
  out.setFrameBuffer(fb);
  out.writePixels(raw.height);
}

// Header::erase of OpenEXR 3.1.5 leaks the attribute (found by ASan): rebuild the header
// without it instead.
void erase_attr(Imf::Header& h, const char* name) {
  Imf::Header copy(h.displayWindow(), h.dataWindow());
  for (auto it = h.begin(); it != h.end(); ++it)
    if (std::strcmp(it.name(), name) != 0) copy.insert(it.name(), it.attribute());
  h = copy;
}

template <class Attr, class V>
void set_attr(Imf::Header& h, const char* name, const V& value) {
  erase_attr(h, name);  // insert() refuses to change an attribute's type
  h.insert(name, Attr(value));
}

void set_channels(RawExr& raw, const std::vector<std::string>& names, Imf::PixelType type) {
  Imf::ChannelList list;
  for (const std::string& n : names) list.insert(n, Imf::Channel(type));
  raw.header.channels() = list;
}

// EXPECT that `fn` throws LutError whose message contains every one of `parts`.
void expect_lut_error(const std::function<void()>& fn, const std::vector<std::string>& parts) {
  try {
    fn();
    ADD_FAILURE() << "expected LutError containing \"" << parts.front() << "\"";
  } catch (const LutError& e) {
    const std::string msg = e.what();
    for (const std::string& p : parts)
      EXPECT_NE(msg.find(p), std::string::npos) << "message: " << msg << "\nmissing: " << p;
  }
}

class LutFile : public ::testing::Test {
 protected:
  void SetUp() override {
    static int counter = 0;
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("skylut_lut_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++) +
            "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  fs::path path(const std::string& name) const { return dir_ / name; }

  // Writes a good table to NAME, rewrites it through OpenEXR after `mutate` as NAME-bad.exr.
  fs::path rewritten(TableKind kind, const std::function<void(RawExr&)>& mutate,
                     Precision precision = Precision::float32) {
    const fs::path good = path("good.exr");
    write_table(good, make_table(kind, precision));
    RawExr raw = read_raw(good);
    mutate(raw);
    const fs::path bad = path("bad.exr");
    write_raw(bad, raw);
    return bad;
  }

  Manifest base_manifest() const {
    Manifest m;
    m.generator_version = "0.1.0";
    m.atmosphere_json = earth_json();
    m.quadrature = "gauss-legendre-8-geometric";
    m.transmittance_samples = 96;
    m.scattering_samples = 48;
    return m;
  }

  fs::path baked_dir(Compression compression = Compression::zip) {
    const fs::path d = path("baked");
    fs::create_directories(d);
    write_table(d / kTransmittanceFile, make_table(TableKind::transmittance), {compression});
    write_table(d / kScatteringRayleighFile, make_table(TableKind::scattering), {compression});
    write_manifest(d, base_manifest());
    return d;
  }

  fs::path dir_;
};

// --- metadata helpers ------------------------------------------------------------------------

TEST(LutMetadata, SizesAndChannelsFollowTheSpec) {
  TableMetadata t = base_meta(TableKind::transmittance);
  EXPECT_EQ(t.width(), 8);   // size_mu
  EXPECT_EQ(t.height(), 5);  // size_r
  EXPECT_EQ(t.channel_names(), (std::vector<std::string>{"R", "G",
                                                         "B"}));
  TableMetadata s = base_meta(TableKind::scattering);
  EXPECT_EQ(s.width(), 10);   // size_nu * size_mu_s
  EXPECT_EQ(s.height(), 12);  // size_r * size_mu
  EXPECT_EQ(s.channel_names(), (std::vector<std::string>{"R", "G", "B"}));  // one component
  s.mie = true;  // both components: a table in memory, never one file
  EXPECT_EQ(s.channel_names(), (std::vector<std::string>{"rayleigh.R", "rayleigh.G", "rayleigh.B",
                                                         "mie.R", "mie.G", "mie.B"}));
  EXPECT_STREQ(to_string(TableKind::scattering), "scattering");
  EXPECT_STREQ(to_string(Precision::float16), "half");
  EXPECT_STREQ(to_string(Precision::float32), "float");
}

// --- content hash ----------------------------------------------------------------------------

TEST(LutHash, MatchesIndependentlyComputedSha256) {
  // 4 x 1 transmittance texels, 3 channels: v_i = i / 4;
  // python3: hashlib.sha256(struct.pack('<12f', *[i * 0.25 for i in range(12)])).hexdigest()
  Table t;
  t.meta = base_meta(TableKind::transmittance);
  t.meta.size_r = 1;
  t.meta.size_mu = 4;
  for (int i = 0; i < 12; ++i) t.pixels.push_back(static_cast<float>(i) * 0.25f);
  EXPECT_EQ(content_hash(t),
            "sha256:7a3c06cfb2fbaf0c864167c11e30fda1f77447e3998d704800da475236c7d7d3");

  // 2 x 4 scattering texels, 6 channels: v_i = (i - 24) / 2; struct '<48f' and '<48e'.
  Table s;
  s.meta = base_meta(TableKind::scattering);
  s.meta.size_r = 1;
  s.meta.size_mu = 4;
  s.meta.size_mu_s = 1;
  s.meta.size_nu = 2;
  s.meta.mie = true;  // both components: six channels, as a table in memory holds them
  for (int i = 0; i < 48; ++i) s.pixels.push_back(static_cast<float>(i - 24) * 0.5f);
  EXPECT_EQ(content_hash(s),
            "sha256:47e142906a91554c99dea8794079ef774f627b5102b1f21bd37c367238c2c074");
  s.meta.precision = Precision::float16;
  EXPECT_EQ(content_hash(s),
            "sha256:26ea28cc611bc55bd96268a5880862e27271853acb37538fce9987c09a43d502");

  s.pixels.pop_back();
  EXPECT_THROW(content_hash(s), LutError);
}

TEST_F(LutFile, FileSha256MatchesSha256sum) {
  write_bytes(path("abc"), "abc");
  EXPECT_EQ(file_sha256(path("abc")),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  expect_lut_error([&] { file_sha256(path("nope")); }, {"nope"});
}

// write_table hashes the bytes it writes (the header's content hash is patched into a
// placeholder after encoding): the reported size and SHA-256 are the file's, the file reads back
// with a valid content hash, for every compression and precision.
TEST_F(LutFile, WrittenFileReportsTheFilesSizeAndSha256) {
  for (const Compression c : {Compression::none, Compression::zip, Compression::zips})
    for (const TableKind kind : {TableKind::transmittance, TableKind::scattering}) {
      const Precision precision =
          kind == TableKind::scattering ? Precision::float16 : Precision::float32;
      const Table t = make_table(kind, precision);
      const fs::path p = path(std::string("w_") + to_string(c) + ".exr");
      WrittenFile written;
      const std::string hash = write_table(p, t, {c}, &written);
      EXPECT_EQ(written.bytes, fs::file_size(p)) << to_string(c);
      EXPECT_EQ(written.sha256, file_sha256(p)) << to_string(c);
      EXPECT_EQ(read_table(p).meta.content_hash, hash) << to_string(c);
      EXPECT_EQ(hash, content_hash(t));
      // The metadata as a reader of the file sees it, so a manifest need not read it back.
      ASSERT_TRUE(written.meta.has_value()) << to_string(c);
      EXPECT_TRUE(*written.meta == read_table_metadata(p)) << to_string(c);
    }
}

// write_manifest takes a file's SHA-256 from the writer when the size agrees (a bake does not
// read 27 MiB back), and hashes the file itself when it does not.
TEST_F(LutFile, WriteManifestUsesWrittenHashesOnlyWhenTheSizeAgrees) {
  const fs::path d = baked_dir();
  const std::uintmax_t bytes = fs::file_size(d / kScatteringRayleighFile);
  const std::string marker(64, 'a');
  Manifest m = write_manifest(d, base_manifest(), {{kScatteringRayleighFile, {bytes, marker, std::nullopt}}});
  for (const ManifestEntry& e : m.tables)
    EXPECT_EQ(e.sha256, e.file == kScatteringRayleighFile ? marker : file_sha256(d / e.file));
  m = write_manifest(d, base_manifest(), {{kScatteringRayleighFile, {bytes + 1, marker, std::nullopt}}});
  for (const ManifestEntry& e : m.tables) EXPECT_EQ(e.sha256, file_sha256(d / e.file));
}

// --- round trips -----------------------------------------------------------------------------

TEST_F(LutFile, TransmittanceRoundTripKeepsMetadataPixelsAndRowOrder) {
  const Table t = make_table(TableKind::transmittance);
  const fs::path p = path("transmittance.exr");
  const std::string hash = write_table(p, t, {Compression::none});
  EXPECT_EQ(hash, content_hash(t));
  EXPECT_EQ(hash.rfind("sha256:", 0), 0u);
  EXPECT_EQ(hash.size(), 71u);

  const Table back = read_table(p);
  const TableMetadata& m = back.meta;
  EXPECT_EQ(m.schema_version, 3);
  EXPECT_EQ(m.kind, TableKind::transmittance);
  EXPECT_EQ(m.size_r, 5);
  EXPECT_EQ(m.size_mu, 8);
  EXPECT_EQ(m.bottom_radius_m, 6360000.0);
  EXPECT_EQ(m.top_radius_m, 6460000.0);
  EXPECT_EQ(m.atmosphere_json, earth_json());
  EXPECT_EQ(m.mapping, "skylut-bruneton-split-horizon");
  EXPECT_EQ(m.mapping_version, 4);
  EXPECT_EQ(m.generator_version, "0.1.0");
  EXPECT_EQ(m.quadrature, "gauss-legendre-8-geometric");
  EXPECT_EQ(m.samples, 96);
  EXPECT_EQ(m.precision, Precision::float32);
  EXPECT_EQ(m.content_hash, hash);
  EXPECT_EQ(back.pixels, t.pixels);  // bit-exact floats
  EXPECT_EQ(back.at(7, 4, 2), pattern(7, 4, 2));

  const TableMetadata header_only = read_table_metadata(p);
  EXPECT_EQ(header_only.content_hash, hash);
  EXPECT_EQ(header_only.size_mu, 8);

  // Independently of read_table: OpenEXR by channel name, and the raw bytes of the file.
  const RawExr raw = read_raw(p);
  EXPECT_EQ(raw.width, 8);
  EXPECT_EQ(raw.height, 5);
  EXPECT_EQ(raw.header.lineOrder(), Imf::INCREASING_Y);
  EXPECT_EQ(raw.header.compression(), Imf::NO_COMPRESSION);
  EXPECT_EQ(raw.header.displayWindow(), raw.header.dataWindow());
  EXPECT_EQ(raw.header.dataWindow().min, Imath::V2i(0, 0));
  const char* names[] = {"R", "G", "B"};
  EXPECT_EQ(raw.channels.size(), 3u);  // exactly these, no plain R, G, B
  for (int c = 0; c < 3; ++c) {
    ASSERT_NE(raw.header.channels().findChannel(names[c]), nullptr);
    EXPECT_EQ(raw.header.channels().findChannel(names[c])->type, Imf::FLOAT);
    for (int y = 0; y < 5; ++y)
      for (int x = 0; x < 8; ++x)
        EXPECT_EQ(raw.channels.at(names[c])[static_cast<std::size_t>(y) * 8 + x],
                  pattern(x, y, c)) << names[c] << " " << x << "," << y;
  }
  // Uncompressed scanline chunks are [int32 y][int32 bytes][optical_depth.B row]
  // [optical_depth.G row][optical_depth.R row] (channels sorted by name) and come last in the
  // file: the first chunk must be row 0.
  const std::string bytes = read_bytes(p);
  const std::size_t chunk = 8 + 3 * 4 * 8;
  ASSERT_GT(bytes.size(), 5 * chunk);
  const std::size_t first = bytes.size() - 5 * chunk;
  std::int32_t y0 = -1;
  std::memcpy(&y0, bytes.data() + first, 4);
  EXPECT_EQ(y0, 0);
  float b00 = 0.0f;
  std::memcpy(&b00, bytes.data() + first + 8, 4);
  EXPECT_EQ(b00, pattern(0, 0, 2));  // channel B of texel (0, 0)
  float r_last = 0.0f;
  std::memcpy(&r_last, bytes.data() + bytes.size() - 4, 4);
  EXPECT_EQ(r_last, pattern(7, 4, 0));  // channel R of texel (7, 4)
}

TEST_F(LutFile, ScatteringRoundTripKeepsMetadataAndChannelMeaning) {
  const Table t = make_table(TableKind::scattering);
  const fs::path p = path("scattering_rayleigh.exr");
  const std::string hash = write_table(p, t);
  const Table back = read_table(p);
  const TableMetadata& m = back.meta;
  EXPECT_EQ(m.kind, TableKind::scattering);
  EXPECT_EQ(m.size_r, 3);
  EXPECT_EQ(m.size_mu, 4);
  EXPECT_EQ(m.size_mu_s, 5);
  EXPECT_EQ(m.size_nu, 2);
  EXPECT_EQ(m.mu_s_min, -0.25);
  EXPECT_EQ(m.samples, 48);
  EXPECT_EQ(m.atmosphere_json, earth_json());
  EXPECT_EQ(m.precision, Precision::float32);
  EXPECT_EQ(m.content_hash, hash);
  EXPECT_EQ(back.pixels, t.pixels);

  const RawExr raw = read_raw(p);
  EXPECT_EQ(raw.width, 10);
  EXPECT_EQ(raw.height, 12);
  EXPECT_EQ(raw.header.compression(), Imf::ZIP_COMPRESSION);
  const auto names = t.meta.channel_names();  // R, G, B: one component (Rayleigh)
  EXPECT_EQ(raw.channels.size(), 3u);
  for (int c = 0; c < 3; ++c)
    for (int y = 0; y < 12; ++y)
      for (int x = 0; x < 10; ++x)
        ASSERT_EQ(raw.channels.at(names[c])[static_cast<std::size_t>(y) * 10 + x],
                  pattern(x, y, c)) << names[c];
  // Attribute types as the spec's table says.
  EXPECT_NE(raw.header.findTypedAttribute<Imf::IntAttribute>("skylut:size_nu"), nullptr);
  EXPECT_NE(raw.header.findTypedAttribute<Imf::DoubleAttribute>("skylut:mu_s_min"), nullptr);
  EXPECT_NE(raw.header.findTypedAttribute<Imf::StringAttribute>("skylut:atmosphere"), nullptr);
  EXPECT_EQ(raw.header.findTypedAttribute<Imf::StringAttribute>("skylut:row_order")->value(),
            "first-scanline-is-row-0");
  // Only the spec's attributes and OpenEXR's required ones.
  for (auto it = raw.header.begin(); it != raw.header.end(); ++it) {
    const std::string name = it.name();
    EXPECT_TRUE(name.rfind("skylut:", 0) == 0 || name == "channels" || name == "compression" ||
                name == "dataWindow" || name == "displayWindow" || name == "lineOrder" ||
                name == "pixelAspectRatio" || name == "screenWindowCenter" ||
                name == "screenWindowWidth")
        << name;
  }
}

TEST_F(LutFile, IdenticalTablesGiveByteIdenticalFiles) {
  for (const Compression c : {Compression::zip, Compression::none}) {
    for (const TableKind k : {TableKind::transmittance, TableKind::scattering}) {
      const Table t = make_table(k);
      write_table(path("a.exr"), t, {c});
      const std::string first = read_bytes(path("a.exr"));
      write_table(path("b.exr"), t, {c});
      write_table(path("a.exr"), t, {c});  // overwrite in place
      EXPECT_FALSE(first.empty());
      EXPECT_EQ(first, read_bytes(path("b.exr")));
      EXPECT_EQ(first, read_bytes(path("a.exr")));
    }
  }
  // ...and a different texel gives a different file and hash.
  Table t = make_table(TableKind::transmittance);
  const std::string h1 = write_table(path("a.exr"), t);
  t.pixels[5] += 1e-3f;
  const std::string h2 = write_table(path("b.exr"), t);
  EXPECT_NE(h1, h2);
  EXPECT_NE(read_bytes(path("a.exr")), read_bytes(path("b.exr")));
}

TEST_F(LutFile, HalfScatteringRoundTripRoundsToHalf) {
  const auto f = [](int x, int y, int c) { return 0.1f + pattern(x, y, c) * 3.7f; };
  const Table t = make_table(TableKind::scattering, Precision::float16, f);
  const fs::path p = path("half.exr");
  const std::string hash = write_table(p, t);
  const Table back = read_table(p);
  EXPECT_EQ(back.meta.precision, Precision::float16);
  EXPECT_EQ(back.meta.content_hash, hash);
  ASSERT_EQ(back.pixels.size(), t.pixels.size());
  int rounded = 0;
  for (std::size_t i = 0; i < t.pixels.size(); ++i) {
    const float expected = static_cast<float>(Imath::half(t.pixels[i]));
    EXPECT_EQ(back.pixels[i], expected) << i;
    rounded += expected != t.pixels[i];
  }
  EXPECT_GT(rounded, 0);  // the pattern really exercises rounding
  // The file holds HALF channels, and the half-rounded table hashes to the same value.
  const RawExr raw = read_raw(p);
  EXPECT_EQ(raw.header.channels().findChannel("B")->type, Imf::HALF);
  EXPECT_EQ(content_hash(back), hash);
  // A value that overflows half is refused.
  Table big = t;
  big.pixels[7] = 70000.0f;
  expect_lut_error([&] { write_table(path("big.exr"), big); },
                   {"big.exr", "x=2", "y=0", "channel G", "70000", "half"});
}

TEST_F(LutFile, HalfTransmittanceIsRefusedAndRejected) {
  expect_lut_error([&] {
    write_table(path("t.exr"), make_table(TableKind::transmittance, Precision::float16));
  }, {"t.exr", "skylut:precision", "half"});
  EXPECT_FALSE(fs::exists(path("t.exr")));
  // HALF channels declared as float, and declared as half: both rejected.
  const fs::path bad = rewritten(TableKind::transmittance, [](RawExr& raw) {
    set_channels(raw, {"R", "G", "B"}, Imf::HALF);
  });
  expect_lut_error([&] { read_table(bad); }, {"bad.exr", "channel", "HALF", "expected FLOAT"});
  const fs::path bad2 = rewritten(TableKind::transmittance, [](RawExr& raw) {
    set_channels(raw, {"R", "G", "B"}, Imf::HALF);
    set_attr<Imf::StringAttribute>(raw.header, "skylut:precision", std::string("half"));
  });
  expect_lut_error([&] { read_table_metadata(bad2); }, {"bad.exr", "skylut:precision", "half"});
}

// --- rejection of damaged and foreign files --------------------------------------------------

TEST_F(LutFile, RejectsFilesThatAreNotExr) {
  write_bytes(path("text.exr"), "this is not an OpenEXR file\n");
  expect_lut_error([&] { read_table(path("text.exr")); }, {"text.exr", "OpenEXR"});
  expect_lut_error([&] { read_table_metadata(path("text.exr")); }, {"text.exr"});
  expect_lut_error([&] { read_table(path("missing.exr")); }, {"missing.exr", "no such file"});
  expect_lut_error([&] { read_table(dir_); }, {"directory"});
}

TEST_F(LutFile, RejectsATruncatedFile) {
  const fs::path p = path("t.exr");
  write_table(p, make_table(TableKind::scattering));
  fs::resize_file(p, fs::file_size(p) / 2);
  expect_lut_error([&] { read_table(p); }, {"t.exr"});
  // Truncated inside the header too.
  fs::resize_file(p, 40);
  expect_lut_error([&] { read_table_metadata(p); }, {"t.exr"});
}

TEST_F(LutFile, RejectsAFlippedPixelByteByContentHash) {
  const fs::path p = path("t.exr");
  write_table(p, make_table(TableKind::transmittance), {Compression::none});
  std::string bytes = read_bytes(p);
  bytes[bytes.size() - 4] ^= 0x01;  // lowest mantissa bit of optical_depth.R at texel (7, 4)
  write_bytes(p, bytes);
  EXPECT_NO_THROW(read_table_metadata(p));  // the header is intact
  expect_lut_error([&] { read_table(p); }, {"t.exr", "skylut:content_hash", "modified"});
}

TEST_F(LutFile, RejectsAChangedTexelUnderTheOldHash) {
  const fs::path bad = rewritten(TableKind::scattering, [](RawExr& raw) {
    raw.channels["G"][3] *= 2.0f;
  });
  expect_lut_error([&] { read_table(bad); }, {"bad.exr", "skylut:content_hash"});
}

TEST_F(LutFile, RejectsOtherSchemaVersions) {
  const fs::path bad = rewritten(TableKind::transmittance, [](RawExr& raw) {
    set_attr<Imf::IntAttribute>(raw.header, "skylut:schema_version", 4);
  });
  expect_lut_error([&] { read_table(bad); }, {"bad.exr", "skylut:schema_version: 4; expected 2 to 3"});
  const fs::path bad2 = rewritten(TableKind::transmittance, [](RawExr& raw) {
    erase_attr(raw.header, "skylut:schema_version");
  });
  expect_lut_error([&] { read_table_metadata(bad2); },
                   {"skylut:schema_version: missing; expected an int"});
}

TEST_F(LutFile, RejectsUnknownTableAndMapping) {
  auto bad = rewritten(TableKind::transmittance, [](RawExr& raw) {
    set_attr<Imf::StringAttribute>(raw.header, "skylut:table", std::string("irradiance"));
  });
  expect_lut_error([&] { read_table(bad); }, {"skylut:table: \"irradiance\"; expected"});
  bad = rewritten(TableKind::transmittance, [](RawExr& raw) {
    set_attr<Imf::StringAttribute>(raw.header, "skylut:mapping", std::string("linear"));
  });
  expect_lut_error([&] { read_table(bad); }, {"skylut:mapping: \"linear\"; expected"});
  bad = rewritten(TableKind::scattering, [](RawExr& raw) {
    set_attr<Imf::IntAttribute>(raw.header, "skylut:mapping_version", 5);
  });
  expect_lut_error([&] { read_table(bad); }, {"skylut:mapping_version: 5; expected 3 to 4"});
  // Version 2 (before scene-profile domains) is rejected too: its readers would ignore a domain.
  bad = rewritten(TableKind::scattering, [](RawExr& raw) {
    set_attr<Imf::IntAttribute>(raw.header, "skylut:mapping_version", 2);
  });
  expect_lut_error([&] { read_table(bad); }, {"skylut:mapping_version: 2; expected 3 to 4"});
  bad = rewritten(TableKind::scattering, [](RawExr& raw) {
    set_attr<Imf::StringAttribute>(raw.header, "skylut:row_order", std::string("flipped"));
  });
  expect_lut_error([&] { read_table(bad); }, {"skylut:row_order"});
}

TEST_F(LutFile, RejectsMissingAttributes) {
  // Common ones in both tables, scattering-only ones in scattering tables.
  for (const char* name : {"skylut:quadrature", "skylut:content_hash", "skylut:atmosphere",
                           "skylut:samples", "skylut:bottom_radius_m", "skylut:precision"}) {
    const fs::path bad = rewritten(TableKind::transmittance, [&](RawExr& raw) {
      erase_attr(raw.header, name);
    });
    expect_lut_error([&] { read_table_metadata(bad); },
                     {"bad.exr", std::string(name) + ": missing"});
  }
  for (const char* name : {"skylut:size_mu_s", "skylut:size_nu", "skylut:mu_s_min"}) {
    const fs::path bad = rewritten(TableKind::scattering, [&](RawExr& raw) {
      erase_attr(raw.header, name);
    });
    expect_lut_error([&] { read_table(bad); }, {std::string(name) + ": missing"});
  }
  // A transmittance table needs none of the scattering-only ones; unknown skylut: attributes
  // are ignored.
  const fs::path ok = rewritten(TableKind::transmittance, [](RawExr& raw) {
    set_attr<Imf::StringAttribute>(raw.header, "skylut:future_field", std::string("x"));
  });
  EXPECT_NO_THROW(read_table(ok));
}

TEST_F(LutFile, RejectsAttributesOfTheWrongType) {
  auto bad = rewritten(TableKind::transmittance, [](RawExr& raw) {
    set_attr<Imf::DoubleAttribute>(raw.header, "skylut:size_r", 5.0);
  });
  expect_lut_error([&] { read_table(bad); },
                   {"skylut:size_r: attribute of type double; expected int"});
  bad = rewritten(TableKind::scattering, [](RawExr& raw) {
    set_attr<Imf::FloatAttribute>(raw.header, "skylut:mu_s_min", -0.25f);
  });
  expect_lut_error([&] { read_table(bad); }, {"skylut:mu_s_min", "float; expected double"});
}

TEST_F(LutFile, RejectsSizesThatDisagreeWithTheImage) {
  auto bad = rewritten(TableKind::transmittance, [](RawExr& raw) {
    set_attr<Imf::IntAttribute>(raw.header, "skylut:size_r", 4);
  });
  expect_lut_error([&] { read_table_metadata(bad); },
                   {"bad.exr", "image size: 8 x 5; expected 8 x 4"});
  bad = rewritten(TableKind::scattering, [](RawExr& raw) {
    set_attr<Imf::IntAttribute>(raw.header, "skylut:size_nu", 1);
  });
  expect_lut_error([&] { read_table(bad); }, {"skylut:size_nu: 1; expected >= 2"});
  bad = rewritten(TableKind::scattering, [](RawExr& raw) {
    set_attr<Imf::IntAttribute>(raw.header, "skylut:size_mu_s", 10);
    set_attr<Imf::IntAttribute>(raw.header, "skylut:size_nu", 1);
  });
  expect_lut_error([&] { read_table(bad); }, {"skylut:size_nu"});
}

TEST_F(LutFile, RejectsMissingOrExtraChannels) {
  auto bad = rewritten(TableKind::scattering, [](RawExr& raw) {
    set_channels(raw, {"R", "B"}, Imf::FLOAT);
  });
  expect_lut_error([&] { read_table(bad); }, {"bad.exr", "channel G: missing"});
  bad = rewritten(TableKind::transmittance, [](RawExr& raw) {
    set_channels(raw, {"R", "G", "B", "A"}, Imf::FLOAT);
  });
  expect_lut_error([&] { read_table(bad); }, {"channel A: unexpected"});
}

TEST_F(LutFile, RejectsNanAndInfTexels) {
  auto bad = rewritten(TableKind::scattering, [](RawExr& raw) {
    raw.channels["G"][2 * 10 + 3] = std::numeric_limits<float>::quiet_NaN();  // (3, 2)
  });
  expect_lut_error([&] { read_table(bad); },
                   {"bad.exr", "x=3", "y=2", "channel G", "nan", "expected a finite value"});
  bad = rewritten(TableKind::transmittance, [](RawExr& raw) {
    // Texel (7, 4), the last one.
    raw.channels["R"][4 * 8 + 7] = -std::numeric_limits<float>::infinity();
  });
  expect_lut_error([&] { read_table(bad); }, {"x=7", "y=4", "channel R", "-inf"});
}

TEST_F(LutFile, RejectsAnAtmosphereThatDoesNotParseOrDisagreesWithTheRadii) {
  auto bad = rewritten(TableKind::transmittance, [](RawExr& raw) {
    set_attr<Imf::StringAttribute>(raw.header, "skylut:atmosphere", std::string("{\"x\": "));
  });
  expect_lut_error([&] { read_table_metadata(bad); }, {"bad.exr", "skylut:atmosphere"});
  bad = rewritten(TableKind::scattering, [](RawExr& raw) {
    set_attr<Imf::DoubleAttribute>(raw.header, "skylut:top_radius_m", 6470000.0);
  });
  expect_lut_error([&] { read_table_metadata(bad); },
                   {"skylut:top_radius_m: 6470000; expected 6460000"});
}

// --- writing: validation and atomicity -------------------------------------------------------

TEST_F(LutFile, WriteValidatesTheTable) {
  Table t = make_table(TableKind::scattering);
  t.pixels.pop_back();
  expect_lut_error([&] { write_table(path("s.exr"), t); }, {"s.exr", "pixel count"});
  t = make_table(TableKind::scattering);
  t.meta.size_mu = 3;
  t.pixels.resize(static_cast<std::size_t>(t.meta.width()) * t.meta.height() * 6, 0.5f);
  expect_lut_error([&] { write_table(path("s.exr"), t); }, {"skylut:size_mu: 3; expected an even"});
  t = make_table(TableKind::transmittance);
  t.meta.size_r = 0;
  expect_lut_error([&] { write_table(path("s.exr"), t); }, {"skylut:size_r: 0; expected > 0"});
  t = make_table(TableKind::transmittance);
  t.meta.bottom_radius_m = 6371000.0;
  expect_lut_error([&] { write_table(path("s.exr"), t); }, {"skylut:bottom_radius_m"});
  t = make_table(TableKind::transmittance);
  t.meta.atmosphere_json = "not json";
  expect_lut_error([&] { write_table(path("s.exr"), t); }, {"skylut:atmosphere"});
  t = make_table(TableKind::transmittance);
  t.meta.samples = 0;
  expect_lut_error([&] { write_table(path("s.exr"), t); }, {"skylut:samples"});
  t = make_table(TableKind::transmittance);
  t.meta.schema_version = 4;
  expect_lut_error([&] { write_table(path("s.exr"), t); }, {"skylut:schema_version"});
  EXPECT_EQ(directory_entries(dir_), std::vector<std::string>{});
}

TEST_F(LutFile, WriteRejectsAnOddOrTooSmallTransmittanceSizeMu) {
  // The transmittance table is split at the horizon like the scattering table: size_mu is even
  // and >= 4. The pixel count matches the size each time, so only size_mu is wrong.
  for (const int size_mu : {7, 5, 3, 1, 2}) {
    Table t = make_table(TableKind::transmittance);
    t.meta.size_mu = size_mu;
    t.pixels.assign(static_cast<std::size_t>(t.meta.width()) * t.meta.height() * 3, 0.5f);
    expect_lut_error([&] { write_table(path("t.exr"), t); },
                     {"t.exr", "skylut:size_mu: " + std::to_string(size_mu) +
                                   "; expected an even number >= 4"});
  }
  EXPECT_EQ(directory_entries(dir_), std::vector<std::string>{});
  // The smallest valid one is written and reads back.
  Table t = make_table(TableKind::transmittance);
  t.meta.size_mu = 4;
  t.pixels.assign(static_cast<std::size_t>(4) * t.meta.height() * 3, 0.5f);
  EXPECT_NO_THROW(write_table(path("t.exr"), t));
  EXPECT_EQ(read_table(path("t.exr")).meta.size_mu, 4);
  // A file with an odd size_mu whose image agrees with it (as a writer of the old format would
  // produce) is rejected by the reader too.
  const fs::path bad = rewritten(TableKind::transmittance, [](RawExr& raw) {
    raw.width = 7;
    raw.header.dataWindow() = Imath::Box2i(Imath::V2i(0, 0), Imath::V2i(6, 4));
    raw.header.displayWindow() = raw.header.dataWindow();
    for (auto& [name, v] : raw.channels) {
      std::vector<float> cut;
      for (int y = 0; y < 5; ++y)
        for (int x = 0; x < 7; ++x) cut.push_back(v[static_cast<std::size_t>(y) * 8 + x]);
      v = cut;
    }
    set_attr<Imf::IntAttribute>(raw.header, "skylut:size_mu", 7);
  });
  ASSERT_EQ(read_raw(bad).width, 7);
  expect_lut_error([&] { read_table_metadata(bad); },
                   {"bad.exr", "skylut:size_mu: 7; expected an even"});
}

TEST_F(LutFile, FailedWriteLeavesTheExistingFileAndNoTemporary) {
  const fs::path p = path("t.exr");
  write_table(p, make_table(TableKind::transmittance));
  const std::string good = read_bytes(p);

  Table nan = make_table(TableKind::transmittance);
  nan.pixels[(2 * 8 + 3) * 3 + 1] = std::numeric_limits<float>::quiet_NaN();  // (3, 2), channel 1
  expect_lut_error([&] { write_table(p, nan); },
                   {"t.exr", "x=3", "y=2", "channel G", "nan"});
  EXPECT_EQ(read_bytes(p), good);
  EXPECT_EQ(directory_entries(dir_), std::vector<std::string>{"t.exr"});
  EXPECT_NO_THROW(read_table(p));

  // A failure after the temporary exists: the destination is a directory, rename() fails.
  fs::create_directories(path("occupied.exr"));
  expect_lut_error([&] { write_table(path("occupied.exr"), make_table(TableKind::transmittance)); },
                   {"occupied.exr", "cannot write"});
  EXPECT_EQ(directory_entries(dir_), (std::vector<std::string>{"occupied.exr", "t.exr"}));
  EXPECT_TRUE(fs::is_empty(path("occupied.exr")));
}

TEST_F(LutFile, UnwritableDirectoryIsAnErrorNamingThePath) {
  // Tests may run as root, so "unwritable" is a parent that is a regular file.
  write_bytes(path("plain"), "x");
  const fs::path p = path("plain") / "t.exr";
  expect_lut_error([&] { write_table(p, make_table(TableKind::transmittance)); },
                   {(path("plain") / "t.exr").string(), "cannot write"});
  expect_lut_error([&] { write_table(path("nodir") / "t.exr", make_table(TableKind::scattering)); },
                   {"nodir"});
  EXPECT_EQ(directory_entries(dir_), std::vector<std::string>{"plain"});
  EXPECT_EQ(read_bytes(path("plain")), "x");
}

// --- manifest and check ----------------------------------------------------------------------

TEST_F(LutFile, ManifestIsWrittenAsSpecifiedAndReadsBack) {
  const fs::path d = baked_dir();
  const std::string text = read_bytes(d / kManifestFile);
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text.back(), '\n');
  EXPECT_EQ(text.rfind("{\n  \"skylut_manifest_version\": 3,\n", 0), 0u);  // 2-space indent
  const Json j = Json::parse(text);
  std::vector<std::string> keys;
  for (auto it = j.begin(); it != j.end(); ++it) keys.push_back(it.key());
  EXPECT_EQ(keys, (std::vector<std::string>{"skylut_manifest_version", "generator_version",
                                            "atmosphere", "tables", "quadrature"}));
  const Json& s = j["tables"]["scattering_rayleigh"];
  keys.clear();
  for (auto it = s.begin(); it != s.end(); ++it) keys.push_back(it.key());
  EXPECT_EQ(keys, (std::vector<std::string>{"file", "width", "height", "sizes", "mu_s_min", "domain",
                                            "components", "precision", "bytes", "sha256", "content_hash"}));
  EXPECT_EQ(s["domain"]["altitude_m"], Json::array({0.0, 100000.0}));  // the full domain
  EXPECT_EQ(s["domain"]["sun_zenith_deg"], Json::array({0.0, 180.0}));
  EXPECT_EQ(s["components"], "rayleigh");
  EXPECT_EQ(s["file"], "scattering_rayleigh.exr");
  EXPECT_EQ(s["width"], 10);
  EXPECT_EQ(s["height"], 12);
  EXPECT_EQ(s["sizes"], (Json{{"r", 3}, {"mu", 4}, {"mu_s", 5}, {"nu", 2}}));
  EXPECT_EQ(s["mu_s_min"], -0.25);
  EXPECT_EQ(s["precision"], "float");
  EXPECT_EQ(s["bytes"], fs::file_size(d / kScatteringRayleighFile));
  EXPECT_EQ(s["sha256"], file_sha256(d / kScatteringRayleighFile));
  EXPECT_EQ(s["content_hash"], read_table_metadata(d / kScatteringRayleighFile).content_hash);
  const Json& t = j["tables"]["transmittance"];
  EXPECT_EQ(t["sizes"], (Json{{"r", 5}, {"mu", 8}}));
  EXPECT_EQ(t["width"], 8);
  EXPECT_EQ(t["height"], 5);
  EXPECT_FALSE(t.contains("mu_s_min"));
  EXPECT_EQ(j["atmosphere"]["bottom_radius_m"], 6360000);
  EXPECT_EQ(j["quadrature"], (Json{{"rule", "gauss-legendre-8-geometric"},
                                   {"transmittance_samples", 96},
                                   {"scattering_samples", 48}}));

  const Manifest m = read_manifest(d);
  EXPECT_EQ(m.manifest_version, 3);
  EXPECT_EQ(m.generator_version, "0.1.0");
  EXPECT_EQ(m.atmosphere_json, earth_json());
  EXPECT_EQ(m.quadrature, "gauss-legendre-8-geometric");
  EXPECT_EQ(m.transmittance_samples, 96);
  EXPECT_EQ(m.scattering_samples, 48);
  ASSERT_EQ(m.tables.size(), 2u);
  EXPECT_EQ(m.tables[0].kind, TableKind::transmittance);
  EXPECT_EQ(m.tables[0].file, "transmittance.exr");
  EXPECT_EQ(m.tables[0].bytes, fs::file_size(d / kTransmittanceFile));
  EXPECT_EQ(m.tables[1].meta.size_mu_s, 5);
  EXPECT_EQ(m.tables[1].meta.mu_s_min, -0.25);
  EXPECT_EQ(m.tables[1].sha256, file_sha256(d / kScatteringRayleighFile));

  EXPECT_NO_THROW(check_directory(d));
  // Rewriting the manifest from the same files is byte-identical, leaves no temporary.
  write_manifest(d, base_manifest());
  EXPECT_EQ(read_bytes(d / kManifestFile), text);
  EXPECT_EQ(directory_entries(d), (std::vector<std::string>{"scattering_rayleigh.exr", "skylut.json",
                                                            "transmittance.exr"}));
}

TEST_F(LutFile, ManifestOfAPartialBake) {
  const fs::path d = path("partial");
  fs::create_directories(d);
  write_table(d / kTransmittanceFile, make_table(TableKind::transmittance));
  Manifest base = base_manifest();
  base.generator_version.clear();  // taken from the table
  const Manifest m = write_manifest(d, base);
  ASSERT_EQ(m.tables.size(), 1u);
  EXPECT_EQ(m.generator_version, "0.1.0");
  EXPECT_NO_THROW(check_directory(d));
  // A table file the manifest does not list is stale.
  write_table(d / kScatteringRayleighFile, make_table(TableKind::scattering));
  expect_lut_error([&] { check_directory(d); }, {"scattering_rayleigh.exr", "not listed"});
  // No tables at all, or tables that disagree with the base: no manifest written.
  const fs::path empty = path("empty");
  fs::create_directories(empty);
  expect_lut_error([&] { write_manifest(empty, base_manifest()); }, {"no table files"});
  EXPECT_FALSE(fs::exists(empty / kManifestFile));
  Manifest wrong = base_manifest();
  wrong.transmittance_samples = 64;
  expect_lut_error([&] { write_manifest(d, wrong); }, {"skylut:samples: 96; expected 64"});
}

TEST_F(LutFile, CheckCatchesAModifiedFile) {
  const fs::path d = baked_dir(Compression::none);
  // Same size (uncompressed), different pixels: a valid table, but not the one listed.
  Table t = make_table(TableKind::transmittance);
  t.pixels[0] = 0.5f;
  write_table(d / kTransmittanceFile, t, {Compression::none});
  expect_lut_error([&] { check_directory(d); },
                   {"transmittance.exr", "sha256", "expected " , "changed after baking"});
}

TEST_F(LutFile, CheckCatchesAResizedFile) {
  const fs::path d = baked_dir();
  std::ofstream(d / kScatteringRayleighFile, std::ios::binary | std::ios::app) << "junk";
  expect_lut_error([&] { check_directory(d); }, {"scattering_rayleigh.exr", "size", "bytes"});
}

TEST_F(LutFile, CheckCatchesAMissingFileAndAMissingManifest) {
  const fs::path d = baked_dir();
  fs::remove(d / kScatteringRayleighFile);
  expect_lut_error([&] { check_directory(d); }, {"scattering_rayleigh.exr", "missing"});
  fs::remove(d / kManifestFile);
  try {
    check_directory(d);
    ADD_FAILURE() << "no throw";
  } catch (const LutError& e) {
    EXPECT_EQ(std::string(e.what()), d.string() + ": no skylut.json; is this a baked directory?");
  }
  expect_lut_error([&] { check_directory(path("nowhere")); }, {"nowhere", "no such directory"});
}

TEST_F(LutFile, CheckCatchesAManifestThatDisagreesWithTheFiles) {
  const fs::path d = baked_dir();
  Json j = Json::parse(read_bytes(d / kManifestFile));
  j["generator_version"] = "9.9.9";
  write_bytes(d / kManifestFile, j.dump(2) + "\n");
  expect_lut_error([&] { check_directory(d); },
                   {"transmittance.exr",
                    "skylut:generator_version: \"0.1.0\"; expected \"9.9.9\""});
}

TEST_F(LutFile, ReadManifestValidatesFieldsAndTypes) {
  const fs::path d = baked_dir();
  const Json good = Json::parse(read_bytes(d / kManifestFile));
  const auto with = [&](const std::function<void(Json&)>& edit) {
    Json j = good;
    edit(j);
    write_bytes(d / kManifestFile, j.dump(2) + "\n");
  };
  with([](Json& j) { j["skylut_manifest_version"] = 4; });
  expect_lut_error([&] { read_manifest(d); },
                   {"skylut.json", "skylut_manifest_version: 4; expected 2 to 3"});
  // Version 2 (no multiple-scattering file) is still read.
  with([](Json& j) { j["skylut_manifest_version"] = 2; });
  EXPECT_EQ(read_manifest(d).manifest_version, 2);
  with([](Json& j) { j.erase("quadrature"); });
  expect_lut_error([&] { read_manifest(d); }, {"quadrature: missing; expected an object"});
  with([](Json& j) { j["tables"]["scattering_rayleigh"]["sizes"]["mu"] = "128"; });
  expect_lut_error([&] { read_manifest(d); },
                   {"tables.scattering_rayleigh.sizes.mu: \"128\"; expected an int"});
  with([](Json& j) { j["tables"]["transmittance"]["width"] = 7; });
  expect_lut_error([&] { read_manifest(d); }, {"tables.transmittance.width: 7; expected 8"});
  with([](Json& j) { j["tables"]["transmittance"]["sha256"] = "abc"; });
  expect_lut_error([&] { read_manifest(d); }, {"tables.transmittance.sha256"});
  with([](Json& j) { j["tables"]["irradiance"] = Json::object(); });
  expect_lut_error([&] { read_manifest(d); }, {"tables.irradiance: unknown table"});
  with([](Json& j) { j["atmosphere"]["top_radius_m"] = 1; });
  expect_lut_error([&] { read_manifest(d); }, {"atmosphere: does not parse"});
  with([](Json& j) { j["tables"]["scattering_rayleigh"]["file"] = "../scattering.exr"; });
  expect_lut_error([&] { read_manifest(d); }, {"tables.scattering_rayleigh.file"});
  write_bytes(d / kManifestFile, "{ not json");
  expect_lut_error([&] { read_manifest(d); }, {"skylut.json", "not valid JSON"});
}

// The manifest is read as strictly as an atmosphere file: a stray or misspelt field, a key
// given twice (nlohmann alone keeps the last one) and a NUL byte are refused; the optional
// `warnings` is an array of strings.
TEST_F(LutFile, ReadManifestRejectsUnknownFieldsDuplicateKeysAndNul) {
  const fs::path d = baked_dir();
  const std::string good = read_bytes(d / kManifestFile);
  const Json good_json = Json::parse(good);
  const auto with = [&](const std::function<void(Json&)>& edit) {
    Json j = good_json;
    edit(j);
    write_bytes(d / kManifestFile, j.dump(2) + "\n");
  };
  with([](Json& j) { j["generator_verison"] = "0.1.0"; });
  expect_lut_error([&] { read_manifest(d); },
                   {"skylut.json", "generator_verison: not a known field", "generator_version"});
  with([](Json& j) { j["tables"]["scattering_rayleigh"]["byte"] = 1; });
  expect_lut_error([&] { read_manifest(d); }, {"tables.scattering_rayleigh.byte: not a known field"});
  with([](Json& j) { j["tables"]["transmittance"]["mu_s_min"] = 0.0; });  // a scattering field
  expect_lut_error([&] { read_manifest(d); }, {"tables.transmittance.mu_s_min: not a known field"});
  with([](Json& j) { j["tables"]["scattering_rayleigh"]["sizes"]["z"] = 1; });
  expect_lut_error([&] { read_manifest(d); }, {"tables.scattering_rayleigh.sizes.z: not a known field"});
  with([](Json& j) { j["tables"]["scattering_rayleigh"]["domain"]["x"] = 1; });
  expect_lut_error([&] { read_manifest(d); }, {"tables.scattering_rayleigh.domain.x: not a known field"});
  with([](Json& j) { j["quadrature"]["nodes"] = 8; });
  expect_lut_error([&] { read_manifest(d); }, {"quadrature.nodes: not a known field"});
  with([](Json& j) { j["warnings"] = Json::array({"a", 1}); });
  expect_lut_error([&] { read_manifest(d); }, {"warnings[1]: 1; expected a string"});
  with([](Json& j) { j["warnings"] = Json::array({"optically thick"}); });
  EXPECT_NO_THROW(read_manifest(d));

  // Duplicates, written as text: the second "bytes" of the scattering entry, and at the top.
  const std::string bytes_key = "\"bytes\": ";
  const std::size_t scattering = good.find("\"scattering_rayleigh\": {");
  ASSERT_NE(scattering, std::string::npos);
  const std::size_t at = good.find(bytes_key, scattering);
  ASSERT_NE(at, std::string::npos);
  write_bytes(d / kManifestFile, good.substr(0, at) + "\"bytes\": 1, " + good.substr(at));
  expect_lut_error([&] { read_manifest(d); },
                   {"skylut.json", "tables.scattering_rayleigh.bytes appears twice"});
  write_bytes(d / kManifestFile, "{\"generator_version\": \"x\", " + good.substr(good.find('{') + 1));
  expect_lut_error([&] { read_manifest(d); }, {"generator_version appears twice"});
  write_bytes(d / kManifestFile, good + std::string(1, '\0') + "junk");
  expect_lut_error([&] { read_manifest(d); }, {"skylut.json", "a NUL byte"});
  write_bytes(d / kManifestFile, good);
  EXPECT_NO_THROW(read_manifest(d));
}

// A FIFO named skylut.json would block an ordinary open (no writer) and a device such as
// /dev/zero never ends: both are refused at once, naming the file; so is an oversized one.
TEST_F(LutFile, ReadManifestRefusesAFifoAndAnOversizedFile) {
  const fs::path d = baked_dir();
  const std::string good = read_bytes(d / kManifestFile);
  fs::remove(d / kManifestFile);
  ASSERT_EQ(::mkfifo((d / kManifestFile).c_str(), 0600), 0);
  expect_lut_error([&] { read_manifest(d); }, {"skylut.json", "a FIFO, not a regular file"});
  expect_lut_error([&] { check_directory(d); }, {"skylut.json", "a FIFO"});
  expect_lut_error([&] { describe_json(d); }, {"skylut.json", "a FIFO"});
  fs::remove(d / kManifestFile);
  // One byte over the cap (kMaxJsonFileBytes): JSON whitespace, so only the size is wrong.
  write_bytes(d / kManifestFile, good + std::string(skylut::atmosphere::kMaxJsonFileBytes + 1 - good.size(), ' '));
  expect_lut_error([&] { read_manifest(d); }, {"skylut.json", "1048577 bytes; at most 1048576"});
  write_bytes(d / kManifestFile, good + std::string(skylut::atmosphere::kMaxJsonFileBytes - good.size(), ' '));
  EXPECT_NO_THROW(read_manifest(d));
}

// A table whose skylut:profile header is not JSON: `info` names the file (LutError, exit 2)
// instead of failing with the JSON library's bare message (exit 1).
TEST_F(LutFile, DescribeNamesATableWithADamagedProfile) {
  const fs::path bad = rewritten(TableKind::scattering, [](RawExr& raw) {
    set_attr<Imf::StringAttribute>(raw.header, "skylut:profile", std::string("{\"name\": \"sky"));
  });
  expect_lut_error([&] { describe_json(bad); }, {"bad.exr", "skylut:profile: not valid JSON"});
  expect_lut_error([&] { describe_text(bad); }, {"bad.exr", "skylut:profile"});
}

// --- describe ---------------------------------------------------------------------------------

TEST_F(LutFile, DescribeJsonOfATableAndADirectory) {
  const fs::path d = baked_dir();
  const Json t = Json::parse(describe_json(d / kScatteringRayleighFile));
  EXPECT_EQ(t["path"], (d / kScatteringRayleighFile).string());
  EXPECT_EQ(t["kind"], "table");
  EXPECT_EQ(t["schema_version"], 3);
  EXPECT_EQ(t["table"], "scattering");
  EXPECT_EQ(t["size_r"], 3);
  EXPECT_EQ(t["size_mu"], 4);
  EXPECT_EQ(t["size_mu_s"], 5);
  EXPECT_EQ(t["size_nu"], 2);
  EXPECT_EQ(t["mu_s_min"], -0.25);
  EXPECT_EQ(t["bottom_radius_m"], 6360000.0);
  EXPECT_EQ(t["top_radius_m"], 6460000.0);
  EXPECT_EQ(t["atmosphere"]["name"], "earth");
  EXPECT_EQ(t["mapping"], "skylut-bruneton-split-horizon");
  EXPECT_EQ(t["mapping_version"], 4);
  EXPECT_EQ(t["generator_version"], "0.1.0");
  EXPECT_EQ(t["quadrature"], "gauss-legendre-8-geometric");
  EXPECT_EQ(t["samples"], 48);
  EXPECT_EQ(t["precision"], "float");
  EXPECT_EQ(t["row_order"], "first-scanline-is-row-0");
  EXPECT_EQ(t["content_hash"], read_table_metadata(d / kScatteringRayleighFile).content_hash);

  const Json dj = Json::parse(describe_json(d));
  EXPECT_EQ(dj["kind"], "directory");
  EXPECT_EQ(dj["path"], d.string());
  EXPECT_EQ(dj["manifest"]["skylut_manifest_version"], 3);
  EXPECT_EQ(dj["manifest"]["tables"]["transmittance"]["sizes"]["mu"], 8);
  EXPECT_EQ(dj["tables"]["transmittance"]["table"], "transmittance");
  EXPECT_EQ(dj["tables"]["transmittance"]["size_mu"], 8);
  EXPECT_EQ(dj["tables"]["transmittance"]["width"], 8);
  EXPECT_EQ(dj["tables"]["transmittance"]["channels"],
            (Json{"R", "G", "B"}));
  EXPECT_EQ(t["channels"], (Json{"R", "G", "B"}));
  EXPECT_FALSE(dj["tables"]["transmittance"].contains("size_nu"));
  EXPECT_EQ(dj["tables"]["scattering_rayleigh"]["content_hash"], t["content_hash"]);

  const std::string text = describe_text(d);
  EXPECT_NE(text.find("generator_version"), std::string::npos);
  EXPECT_NE(text.find("size_mu_s"), std::string::npos);
  EXPECT_NE(text.find(t["content_hash"].get<std::string>()), std::string::npos);
  const std::string ttext = describe_text(d / kTransmittanceFile);
  EXPECT_NE(ttext.find("transmittance table"), std::string::npos);
  EXPECT_NE(ttext.find("samples"), std::string::npos);
  EXPECT_NE(ttext.find("R, G, B"), std::string::npos)
      << ttext;
  expect_lut_error([&] { describe_json(path("nothing")); }, {"nothing"});
}

// info lists every skylut: attribute of skylut:metadata_json, the multiple-scattering method of
// the multiple component included (absent, it is single scattering).
TEST_F(LutFile, DescribeListsEveryMetadataJsonField) {
  Table s = make_table(TableKind::scattering);
  s.meta.rayleigh = false;
  s.meta.multiple = true;
  s.meta.multiple_scattering = "approx";
  write_table(path("approx.exr"), s);
  const Json t = Json::parse(describe_json(path("approx.exr")));
  EXPECT_EQ(t["multiple_scattering"], "approx");
  const Json metadata = Json::parse(read_raw(path("approx.exr")).header.typedAttribute<Imf::StringAttribute>(
                                                                       "skylut:metadata_json").value());
  for (const auto& [key, value] : metadata.items()) EXPECT_EQ(t[key], value) << key;
  EXPECT_NE(describe_text(path("approx.exr")).find("multiple_scattering approx"), std::string::npos);
  write_table(path("single.exr"), make_table(TableKind::scattering));
  EXPECT_FALSE(Json::parse(describe_json(path("single.exr"))).contains("multiple_scattering"));
}

// --- other tools -----------------------------------------------------------------------------

TEST_F(LutFile, OiiotoolListsTheSkylutAttributes) {
  if (std::system("command -v oiiotool >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "oiiotool is not on PATH (Debian package openimageio-tools)";
  const auto info = [](const fs::path& p) {
    const std::string command = "oiiotool --info -v '" + p.string() + "' 2>&1";
    FILE* pipe = ::popen(command.c_str(), "r");
    EXPECT_NE(pipe, nullptr);
    std::string out;
    if (pipe == nullptr) return out;
    char buffer[4096];
    std::size_t n = 0;
    while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) out.append(buffer, n);
    EXPECT_EQ(::pclose(pipe), 0) << out;
    return out;
  };
  const fs::path s = path("scattering_rayleigh.exr");
  write_table(s, make_table(TableKind::scattering));
  const std::string out = info(s);
  for (const char* attr : {"skylut:schema_version", "skylut:table", "skylut:size_mu_s",
                           "skylut:mu_s_min", "skylut:atmosphere", "skylut:content_hash",
                           "skylut:row_order", "R", "B"})
    EXPECT_NE(out.find(attr), std::string::npos) << attr << " not in:\n" << out;
  const fs::path t = path("transmittance.exr");
  write_table(t, make_table(TableKind::transmittance));
  const std::string tout = info(t);
  for (const char* attr : {"skylut:table", "skylut:size_mu", "R",
                           "G", "B"})
    EXPECT_NE(tout.find(attr), std::string::npos) << attr << " not in:\n" << tout;
}

}  // namespace

// The header-only reader (exr_table_reader.hpp, OpenEXR alone) reads what write_table writes,
// texel for texel, and rejects what the versioning rule says a reader must reject.
namespace header_only_reader {
static_assert(skylut::lut_formats::exr_reader::kSchemaVersion == skylut::lut_formats::kSchemaVersion);
static_assert(skylut::lut_formats::exr_reader::kMappingVersion == skylut::lut_formats::kMappingVersion);
}  // namespace header_only_reader

TEST_F(LutFile, HeaderOnlyReaderReadsWhatWriteTableWrites) {
  for (const TableKind kind : {TableKind::transmittance, TableKind::scattering})
    for (const Precision precision : {Precision::float32, Precision::float16}) {
      if (kind == TableKind::transmittance && precision == Precision::float16) continue;
      const fs::path file = path(std::string(to_string(kind)) + to_string(precision) + ".exr");
      write_table(file, make_table(kind, precision));
      const Table want = read_table(file);
      const skylut::lut_formats::exr_reader::TableFile got = skylut::lut_formats::exr_reader::read_table_file(file.string());
      EXPECT_EQ(got.table, to_string(kind));
      EXPECT_EQ(got.width, want.meta.width());
      EXPECT_EQ(got.height, want.meta.height());
      EXPECT_EQ(got.size_r, want.meta.size_r);
      EXPECT_EQ(got.size_mu, want.meta.size_mu);
      EXPECT_EQ(got.size_mu_s, want.meta.size_mu_s);
      EXPECT_EQ(got.size_nu, want.meta.size_nu);
      EXPECT_EQ(got.channels, want.meta.channel_names());
      EXPECT_EQ(got.atmosphere_json, want.meta.atmosphere_json);
      EXPECT_EQ(got.bottom_radius_m, want.meta.bottom_radius_m);
      // Same file, same OpenEXR conversion (half -> float included): identical floats.
      EXPECT_EQ(got.pixels, want.pixels);
    }
}

TEST_F(LutFile, HeaderOnlyReaderRejectsWhatTheVersioningRuleRejects) {
  auto expect_error = [](const fs::path& file, const std::string& part) {
    try {
      skylut::lut_formats::exr_reader::read_table_file(file.string());
      ADD_FAILURE() << "expected an error containing " << part;
    } catch (const std::runtime_error& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(part), std::string::npos) << msg;
      EXPECT_NE(msg.find(file.string()), std::string::npos) << msg;  // names the file
    }
  };
  expect_error(rewritten(TableKind::scattering,
                         [](RawExr& r) { set_attr<Imf::IntAttribute>(r.header, "skylut:schema_version", 4); }),
               "skylut:schema_version = 4");
  expect_error(rewritten(TableKind::scattering,
                         [](RawExr& r) { set_attr<Imf::IntAttribute>(r.header, "skylut:mapping_version", 1); }),
               "skylut:mapping");
  expect_error(rewritten(TableKind::transmittance, [](RawExr& r) { erase_attr(r.header, "skylut:size_r"); }),
               "skylut:size_r: missing");
  expect_error(rewritten(TableKind::transmittance,
                         [](RawExr& r) { set_attr<Imf::IntAttribute>(r.header, "skylut:size_mu", 6); }),
               "data window");
  expect_error(rewritten(TableKind::transmittance,
                         [](RawExr& r) {
                           set_channels(r, {"R", "G"}, Imf::FLOAT);
                         }),
               "channel B: missing");
  expect_error(rewritten(TableKind::transmittance,
                         [](RawExr& r) { r.channels["G"][3] = std::nanf(""); }),
               "channel G is not finite");
  // Truncated and non-EXR files.
  const fs::path good = path("good.exr");
  write_table(good, make_table(TableKind::transmittance));
  const auto size = fs::file_size(good);
  const fs::path cut = path("cut.exr");
  fs::copy_file(good, cut);
  fs::resize_file(cut, size / 2);
  expect_error(cut, "not a readable OpenEXR table");
  const fs::path text = path("text.exr");
  std::ofstream(text) << "not an image\n";
  expect_error(text, "not a readable OpenEXR table");
}


// --- compressions (docs/lut_format.md "Images", docs/benchmarks.md "Writing the tables") -----

namespace {
// A scattering table of 40 rows (size_r 10 x size_mu 4): three ZIP chunks of 16 lines and 40
// ZIPS chunks, so the writer threads have chunks to share.
Table tall_scattering() {
  Table t = make_table(TableKind::scattering);
  t.meta.size_r = 10;
  const int w = t.meta.width(), h = t.meta.height(), nc = t.channels();
  t.pixels.resize(static_cast<std::size_t>(w) * h * nc);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < nc; ++c)
        t.pixels[(static_cast<std::size_t>(y) * w + x) * nc + c] = pattern(x, y, c);
  return t;
}
}  // namespace

TEST_F(LutFile, CompressionNamesRoundTripAndOthersAreRefused) {
  for (const Compression c : {Compression::zip, Compression::zips, Compression::none})
    EXPECT_EQ(parse_compression(to_string(c)), c) << to_string(c);
  EXPECT_STREQ(to_string(Compression::zips), "zips");
  for (const char* other : {"", "ZIP", "piz", "zip ", "b44"})
    EXPECT_FALSE(parse_compression(other).has_value()) << other;
}

TEST_F(LutFile, EveryCompressionAndLevelRoundTripsThroughBothReaders) {
  const Table t = tall_scattering();
  const std::string hash = content_hash(t);
  struct Case {
    Compression c;
    int level;
    Imf::Compression exr;
  };
  for (const Case k : {Case{Compression::zip, 1, Imf::ZIP_COMPRESSION},
                       Case{Compression::zip, 4, Imf::ZIP_COMPRESSION},
                       Case{Compression::zip, 9, Imf::ZIP_COMPRESSION},
                       Case{Compression::zips, 4, Imf::ZIPS_COMPRESSION},
                       Case{Compression::none, 4, Imf::NO_COMPRESSION}}) {
    const fs::path p = path(std::string(to_string(k.c)) + std::to_string(k.level) + ".exr");
    WriteOptions w;
    w.compression = k.c;
    w.zip_level = k.level;
    // The content hash is of the texels: the same whatever the compression.
    EXPECT_EQ(write_table(p, t, w), hash) << p;
    const Table back = read_table(p);
    EXPECT_EQ(back.pixels, t.pixels) << p;
    EXPECT_EQ(read_raw(p).header.compression(), k.exr) << p;
    const auto got = skylut::lut_formats::exr_reader::read_table_file(p.string());
    EXPECT_EQ(got.pixels, t.pixels) << p;
    EXPECT_EQ(skylut::lut_formats::exr_reader::detail::header_structure_problem(p.string()), "") << p;
  }
}

TEST_F(LutFile, FileBytesDoNotDependOnTheWriterThreadCount) {
  const Table t = tall_scattering();
  for (const Compression c : {Compression::zip, Compression::zips, Compression::none}) {
    WriteOptions one;
    one.compression = c;
    one.threads = 1;
    WriteOptions many = one;
    many.threads = 4;
    write_table(path("one.exr"), t, one);
    write_table(path("many.exr"), t, many);
    const std::string bytes = read_bytes(path("one.exr"));
    EXPECT_FALSE(bytes.empty());
    EXPECT_EQ(bytes, read_bytes(path("many.exr"))) << to_string(c);
  }
  // The level changes the deflate stream (so it is applied), not the texels.
  WriteOptions fast;
  fast.zip_level = 1;
  WriteOptions best;
  best.zip_level = 9;
  write_table(path("fast.exr"), t, fast);
  write_table(path("best.exr"), t, best);
  EXPECT_NE(read_bytes(path("fast.exr")), read_bytes(path("best.exr")));
  EXPECT_EQ(read_table(path("fast.exr")).pixels, read_table(path("best.exr")).pixels);
}

TEST_F(LutFile, BadZipLevelOrThreadCountIsRefusedAndKeepsTheFile) {
  const Table t = make_table(TableKind::transmittance);
  const fs::path p = path("kept.exr");
  write_table(p, t);
  const std::string before = read_bytes(p);
  WriteOptions w;
  w.zip_level = 0;
  expect_lut_error([&] { write_table(p, t, w); }, {"kept.exr", "zip level: 0", "1 to 9"});
  w.zip_level = 10;
  expect_lut_error([&] { write_table(p, t, w); }, {"zip level: 10"});
  w = WriteOptions{};
  w.threads = -1;
  expect_lut_error([&] { write_table(p, t, w); }, {"kept.exr", "write threads: -1", "0 (one per hardware thread) to 256"});
  EXPECT_EQ(read_bytes(p), before);
  // No compression has no level to check.
  w = WriteOptions{};
  w.compression = Compression::none;
  w.zip_level = 0;
  EXPECT_NO_THROW(write_table(p, t, w));
}

// --- schema 3: plain channels, one component per file ------------------------------------

TEST_F(LutFile, BothComponentsAreWrittenAsTwoPlainFilesAndMergedBack) {
  const Table both = both_components_table();
  // One file cannot hold six channels.
  expect_lut_error([&] { write_table(path("both.exr"), both); },
                   {"both.exr", "channels: 6 (rayleigh,mie)", "at most 3", "scattering_parts"});
  const std::vector<Table> parts = scattering_parts(both);
  ASSERT_EQ(parts.size(), 2u);
  EXPECT_STREQ(scattering_part_file(parts[0].meta), "scattering_rayleigh.exr");
  EXPECT_STREQ(scattering_part_file(parts[1].meta), "scattering_mie.exr");
  for (const Table& part : parts) write_table(path(scattering_part_file(part.meta)), part);
  const Table r = read_table(path("scattering_rayleigh.exr")), m = read_table(path("scattering_mie.exr"));
  EXPECT_EQ(r.meta.components(), "rayleigh");
  EXPECT_EQ(m.meta.components(), "mie");
  // Plain channel names only (OpenEXR lists them sorted).
  std::vector<std::string> names;
  const RawExr raw = read_raw(path("scattering_mie.exr"));
  for (auto it = raw.header.channels().begin(); it != raw.header.channels().end(); ++it) names.push_back(it.name());
  EXPECT_EQ(names, (std::vector<std::string>{"B", "G", "R"}));
  // Mie's G at texel (3, 2) is the table's channel 4 there.
  EXPECT_EQ(m.at(3, 2, 1), pattern(3, 2, 4));
  const Table merged = merge_scattering_parts(&r, &m, nullptr, "dir");
  EXPECT_EQ(merged.pixels, both.pixels);
  EXPECT_TRUE(merged.meta.rayleigh && merged.meta.mie);
  // Parts of different bakes are refused.
  Table other = m;
  other.meta.samples = 7;
  expect_lut_error([&] { (void)merge_scattering_parts(&r, &other, nullptr, "dir"); }, {"dir", "disagree"});
}

// Mapping version 4 changed only the multiple component's view axis: a version 3 file of any
// other table is read as it is, a version 3 multiple component is refused by both readers with
// a message to re-bake (docs/lut_format.md "Versioning rule").
TEST_F(LutFile, MappingVersion3IsReadExceptTheMultipleComponent) {
  const fs::path v3 = rewritten(TableKind::scattering, [](RawExr& raw) {
    set_attr<Imf::IntAttribute>(raw.header, "skylut:mapping_version", 3);
  });
  const Table old = read_table(v3);
  EXPECT_EQ(old.meta.mapping_version, 3);
  EXPECT_EQ(old.pixels, make_table(TableKind::scattering).pixels);
  EXPECT_NO_THROW(skylut::lut_formats::exr_reader::read_table_file(v3.string()));
  TableMetadata meta = base_meta(TableKind::scattering);
  meta.rayleigh = false;
  meta.multiple = true;
  meta.multiple_scattering = "orders";
  write_table(path("multiple.exr"), table_of(meta));
  RawExr raw = read_raw(path("multiple.exr"));
  set_attr<Imf::IntAttribute>(raw.header, "skylut:mapping_version", 3);
  write_raw(path("multiple_v3.exr"), raw);
  expect_lut_error([&] { read_table(path("multiple_v3.exr")); },
                   {"multiple_v3.exr", "skylut:mapping_version: 3", "re-bake", "--multiple-scattering orders"});
  try {
    skylut::lut_formats::exr_reader::read_table_file(path("multiple_v3.exr").string());
    ADD_FAILURE() << "the header-only reader read a version 3 multiple component";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("re-bake"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(read_table(path("multiple.exr")));  // version 4 itself is read
}

// A table with all three components: each is its own plain file, the multiple component in
// scattering_multiple.exr with its method, and the three merge back into the same table.
TEST_F(LutFile, TheMultipleComponentIsItsOwnFileAndMergesBack) {
  TableMetadata meta = base_meta(TableKind::scattering);
  meta.mie = true;
  meta.multiple = true;
  meta.multiple_scattering = "orders";
  const Table all = table_of(meta);
  ASSERT_EQ(all.channels(), 9);
  EXPECT_EQ(all.meta.components(), "rayleigh,mie,multiple");
  EXPECT_EQ(first_channel(all.meta, ScatteringComponent::multiple), 6);
  const std::vector<Table> parts = scattering_parts(all);
  ASSERT_EQ(parts.size(), 3u);
  EXPECT_STREQ(scattering_part_file(parts[2].meta), "scattering_multiple.exr");
  // Only the multiple part carries the method: the others hold single scattering.
  EXPECT_EQ(parts[0].meta.multiple_scattering, "none");
  EXPECT_EQ(parts[1].meta.multiple_scattering, "none");
  EXPECT_EQ(parts[2].meta.multiple_scattering, "orders");
  for (const Table& part : parts) write_table(path(scattering_part_file(part.meta)), part);
  const Table r = read_table(path("scattering_rayleigh.exr")), m = read_table(path("scattering_mie.exr")),
              ms = read_table(path("scattering_multiple.exr"));
  EXPECT_EQ(ms.meta.components(), "multiple");
  EXPECT_EQ(ms.meta.multiple_scattering, "orders");
  EXPECT_EQ(ms.at(3, 2, 1), pattern(3, 2, 7));  // the multiple G is channel 7 in memory
  const Table merged = merge_scattering_parts(&r, &m, &ms, "dir");
  EXPECT_EQ(merged.pixels, all.pixels);
  EXPECT_EQ(merged.meta.components(), "rayleigh,mie,multiple");
  EXPECT_EQ(merged.meta.multiple_scattering, "orders");
  // Multiple scattering needs the Rayleigh part it was baked with.
  expect_lut_error([&] { (void)merge_scattering_parts(nullptr, &m, &ms, "dir"); },
                   {"dir", "scattering_multiple.exr without scattering_rayleigh.exr"});
  // A method without the component, and the component without a method, are refused.
  Table wrong = r;
  wrong.meta.multiple_scattering = "approx";
  expect_lut_error([&] { write_table(path("wrong.exr"), wrong); },
                   {"wrong.exr", "skylut:multiple_scattering: \"approx\"", "exactly when"});
  wrong = ms;
  wrong.meta.multiple_scattering = "none";
  expect_lut_error([&] { write_table(path("wrong.exr"), wrong); }, {"wrong.exr", "skylut:multiple_scattering"});
}

// Schema 2 files are still read: single scattering unchanged. Those with multiple scattering
// folded into their Rayleigh values are refused with how to re-bake them.
TEST_F(LutFile, SchemaTwoIsReadExceptFoldedMultipleScattering) {
  const fs::path two = rewritten(TableKind::scattering, [](RawExr& raw) {
    set_attr<Imf::IntAttribute>(raw.header, "skylut:schema_version", 2);
  });
  const Table back = read_table(two);
  EXPECT_EQ(back.meta.schema_version, 2);
  EXPECT_EQ(back.pixels, make_table(TableKind::scattering).pixels);
  EXPECT_EQ(skylut::lut_formats::exr_reader::read_table_file(two.string()).pixels.size(), back.pixels.size());
  const fs::path folded = rewritten(TableKind::scattering, [](RawExr& raw) {
    set_attr<Imf::IntAttribute>(raw.header, "skylut:schema_version", 2);
    raw.header.insert("skylut:multiple_scattering", Imf::StringAttribute("approx"));
  });
  expect_lut_error([&] { read_table(folded); }, {"bad.exr", "skylut:multiple_scattering: \"approx\"",
                                                 "schema 2", "folded", "re-bake", "--multiple-scattering approx"});
  EXPECT_THROW(skylut::lut_formats::exr_reader::read_table_file(folded.string()), std::runtime_error);
  // A schema 2 file cannot hold the multiple component.
  const fs::path early = rewritten(TableKind::scattering, [](RawExr& raw) {
    set_attr<Imf::IntAttribute>(raw.header, "skylut:schema_version", 2);
    set_attr<Imf::StringAttribute>(raw.header, "skylut:components", std::string("multiple"));
    raw.header.insert("skylut:multiple_scattering", Imf::StringAttribute("approx"));
  });
  expect_lut_error([&] { read_table(early); }, {"bad.exr", "skylut:components: \"multiple\""});
}

// write_table_files writes a directory's table files side by side: each file is byte-identical
// to the one write_table writes from scattering_parts one after the other, `written` reports
// every file, and a failing part leaves no file of its own while the error reaches the caller.
TEST_F(LutFile, TableFilesWrittenSideBySideEqualTheFilesWrittenOneByOne) {
  const Table both = both_components_table();
  const Table transmittance = make_table(TableKind::transmittance);
  const fs::path one = path("one_by_one"), side = path("side_by_side");
  fs::create_directories(one);
  fs::create_directories(side);
  write_table(one / kTransmittanceFile, transmittance);
  for (const Table& part : scattering_parts(both)) write_table(one / scattering_part_file(part.meta), part);
  std::vector<std::string> reported;
  std::mutex mutex;
  const std::map<std::string, WrittenFile> written =
      write_table_files(side, &transmittance, &both, {}, [&](const std::string& file) {
        const std::lock_guard<std::mutex> lock(mutex);
        reported.push_back(file);
      });
  ASSERT_EQ(written.size(), 3u);
  EXPECT_EQ(reported.size(), 3u);
  for (const char* file : {kTransmittanceFile, kScatteringRayleighFile, kScatteringMieFile}) {
    EXPECT_EQ(read_bytes(side / file), read_bytes(one / file)) << file;
    ASSERT_TRUE(written.count(file)) << file;
    EXPECT_EQ(written.at(file).bytes, fs::file_size(side / file)) << file;
    EXPECT_EQ(written.at(file).sha256, file_sha256(side / file)) << file;
    EXPECT_TRUE(written.at(file).meta && *written.at(file).meta == read_table_metadata(side / file)) << file;
  }
  // One component alone, or none (transmittance only).
  Table rayleigh_only = scattering_part(both, ScatteringComponent::rayleigh);
  fs::create_directories(path("rayleigh_only"));
  fs::create_directories(path("transmittance_only"));
  EXPECT_EQ(write_table_files(path("rayleigh_only"), nullptr, &rayleigh_only).size(), 1u);
  EXPECT_EQ(write_table_files(path("transmittance_only"), &transmittance, nullptr).size(), 1u);
  expect_lut_error([&] { (void)scattering_part(rayleigh_only, ScatteringComponent::mie); }, {"no mie component"});
  // A NaN in the Mie values: the Mie file fails, the error names it and no Mie file is left.
  Table bad = both;
  bad.pixels[4] = std::numeric_limits<float>::quiet_NaN();
  const fs::path failed = path("failed");
  fs::create_directories(failed);
  expect_lut_error([&] { (void)write_table_files(failed, &transmittance, &bad); }, {kScatteringMieFile});
  EXPECT_FALSE(fs::exists(failed / kScatteringMieFile));
}

TEST_F(LutFile, SchemaOneFilesAndDirectoriesAreRefusedWithHowToRebake) {
  const fs::path old = rewritten(TableKind::transmittance, [](RawExr& raw) {
    set_attr<Imf::IntAttribute>(raw.header, "skylut:schema_version", 1);
  });
  expect_lut_error([&] { read_table(old); }, {"bad.exr", "skylut:schema_version: 1", "previous layout", "re-bake",
                                              "skylut bake"});
  const fs::path d = baked_dir();
  {
    Json j = Json::parse(read_bytes(d / kManifestFile));
    j["skylut_manifest_version"] = 1;
    std::ofstream(d / kManifestFile) << j.dump(2);
  }
  expect_lut_error([&] { check_directory(d); }, {"skylut_manifest_version: 1", "previous layout", "re-bake"});
  write_manifest(d, base_manifest());
  check_directory(d);
  fs::copy_file(d / kScatteringRayleighFile, d / kScatteringFile);
  expect_lut_error([&] { check_directory(d); }, {"scattering.exr", "schema 1", "re-bake"});
}

TEST_F(LutFile, StringAttributeCarriesEveryDouble) {
  const fs::path p = path("s.exr");
  write_table(p, make_table(TableKind::scattering));
  const RawExr raw = read_raw(p);
  const auto* text = raw.header.findTypedAttribute<Imf::StringAttribute>("skylut:metadata_json");
  ASSERT_NE(text, nullptr);
  const Json j = Json::parse(text->value());
  int doubles = 0;
  for (auto it = raw.header.begin(); it != raw.header.end(); ++it) {
    const auto* d = dynamic_cast<const Imf::DoubleAttribute*>(&it.attribute());
    if (!d) continue;
    ++doubles;
    const std::string name = std::string(it.name()).substr(std::strlen("skylut:"));
    ASSERT_TRUE(j.contains(name)) << name;
    EXPECT_EQ(j[name].get<double>(), d->value()) << name;
  }
  EXPECT_EQ(doubles, 7);  // mu_s_min, the four domain bounds, the two radii
  EXPECT_EQ(j["content_hash"], read_table(p).meta.content_hash);
}
