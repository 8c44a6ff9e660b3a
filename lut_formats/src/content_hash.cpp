// SHA-256 (OpenSSL EVP) of a table's pixel data (docs/lut_format.md "Content hash") and of
// whole files.
#include <algorithm>
#include <array>
#include <bit>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include <Imath/half.h>
#include <openssl/evp.h>

#include "lut_internal.hpp"

namespace skylut::lut_formats {
namespace {

struct MdCtxDeleter {
  void operator()(EVP_MD_CTX* ctx) const { EVP_MD_CTX_free(ctx); }
};

// Incremental SHA-256; every OpenSSL failure becomes a LutError.
class Sha256 {
 public:
  Sha256() : ctx_(EVP_MD_CTX_new()) {
    if (!ctx_ || EVP_DigestInit_ex(ctx_.get(), EVP_sha256(), nullptr) != 1)
      throw LutError("SHA-256: OpenSSL EVP initialisation failed");
  }
  void update(const unsigned char* data, std::size_t size) {
    if (size != 0 && EVP_DigestUpdate(ctx_.get(), data, size) != 1)
      throw LutError("SHA-256: OpenSSL EVP_DigestUpdate failed");
  }
  std::string hex_digest() {
    std::array<unsigned char, EVP_MAX_MD_SIZE> digest{};
    unsigned int length = 0;
    if (EVP_DigestFinal_ex(ctx_.get(), digest.data(), &length) != 1 || length != 32)
      throw LutError("SHA-256: OpenSSL EVP_DigestFinal_ex failed");
    static const char* hex = "0123456789abcdef";
    std::string out;
    out.reserve(64);
    for (unsigned int i = 0; i < length; ++i) {
      out += hex[digest[i] >> 4];
      out += hex[digest[i] & 15];
    }
    return out;
  }

 private:
  std::unique_ptr<EVP_MD_CTX, MdCtxDeleter> ctx_;
};

bool is_lower_hex(std::string_view text) {
  for (const char c : text)
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'))) return false;
  return true;
}

}  // namespace

namespace detail {

std::string pixel_hash(const float* pixels, std::size_t count, Precision precision) {
  Sha256 sha;
  // The hashed bytes are the little-endian IEEE bits (docs/lut_format.md "Content hash"): on a
  // little-endian host those of a float32 table are its memory, hashed in place.
  if constexpr (std::endian::native == std::endian::little) {
    if (precision == Precision::float32) {
      static_assert(sizeof(float) == 4);
      sha.update(reinterpret_cast<const unsigned char*>(pixels), count * sizeof(float));
      return "sha256:" + sha.hex_digest();
    }
  }
  constexpr std::size_t kChunk = 16384;  // values per update
  std::vector<unsigned char> buffer;
  buffer.reserve(kChunk * 4);
  for (std::size_t start = 0; start < count; start += kChunk) {
    const std::size_t end = std::min(count, start + kChunk);
    buffer.clear();
    for (std::size_t i = start; i < end; ++i) {
      if (precision == Precision::float32) {
        const auto bits = std::bit_cast<std::uint32_t>(pixels[i]);
        buffer.push_back(static_cast<unsigned char>(bits & 0xffu));
        buffer.push_back(static_cast<unsigned char>((bits >> 8) & 0xffu));
        buffer.push_back(static_cast<unsigned char>((bits >> 16) & 0xffu));
        buffer.push_back(static_cast<unsigned char>((bits >> 24) & 0xffu));
      } else {
        const std::uint16_t bits = Imath::half(pixels[i]).bits();
        buffer.push_back(static_cast<unsigned char>(bits & 0xffu));
        buffer.push_back(static_cast<unsigned char>((bits >> 8) & 0xffu));
      }
    }
    sha.update(buffer.data(), buffer.size());
  }
  return "sha256:" + sha.hex_digest();
}

std::string bytes_sha256(const char* data, std::size_t size) {
  Sha256 sha;
  sha.update(reinterpret_cast<const unsigned char*>(data), size);
  return sha.hex_digest();
}

bool is_sha256_hex(std::string_view text) { return text.size() == 64 && is_lower_hex(text); }

bool is_content_hash(std::string_view text) {
  return text.size() == 71 && text.substr(0, 7) == "sha256:" && is_sha256_hex(text.substr(7));
}

}  // namespace detail

std::string content_hash(const Table& table) {
  const std::string where = "content_hash";
  const std::size_t expected = detail::pixel_count(table.meta, where);
  if (table.pixels.size() != expected)
    detail::fail(where, "pixel count: " + std::to_string(table.pixels.size()) + "; expected " +
                            std::to_string(expected) + " (width * height * channels)");
  return detail::pixel_hash(table.pixels.data(), table.pixels.size(), table.meta.precision);
}

std::string file_sha256(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    detail::fail(path, "not a regular file; expected a file to hash");
  std::ifstream in(path, std::ios::binary);
  if (!in) detail::fail(path, std::string("cannot open for reading: ") + std::strerror(errno));
  Sha256 sha;
  std::vector<char> buffer(1 << 16);
  while (in) {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    const std::streamsize got = in.gcount();
    if (got > 0)
      sha.update(reinterpret_cast<const unsigned char*>(buffer.data()),
                 static_cast<std::size_t>(got));
  }
  if (in.bad()) detail::fail(path, "read error while hashing");
  return sha.hex_digest();
}

}  // namespace skylut::lut_formats
