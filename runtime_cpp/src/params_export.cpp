// The parameter block by member name and as bytes (docs/lut_format.md "Manifest").
#include "skylut/runtime_cpp/params_export.hpp"

#include <bit>
#include <cstddef>
#include <cstring>
#include <stdexcept>

namespace skylut::runtime_cpp {

const std::vector<ParamsMemberLayout>& params_layout() {
  // Offsets from offsetof: the table cannot drift from the struct.
#define SKYLUT_MEMBER(name, floats) \
  ParamsMemberLayout{#name, floats, static_cast<int>(offsetof(SkylutParamsBlock, name) / sizeof(float))}
  static const std::vector<ParamsMemberLayout> layout = {
      SKYLUT_MEMBER(solar_irradiance, 3),
      SKYLUT_MEMBER(bottom_radius_m, 1),
      SKYLUT_MEMBER(rayleigh_scattering_per_m, 3),
      SKYLUT_MEMBER(thickness_m, 1),
      SKYLUT_MEMBER(rayleigh_extinction_per_m, 3),
      SKYLUT_MEMBER(rayleigh_inverse_scale_height_per_m, 1),
      SKYLUT_MEMBER(mie_scattering_per_m, 3),
      SKYLUT_MEMBER(mie_inverse_scale_height_per_m, 1),
      SKYLUT_MEMBER(mie_extinction_per_m, 3),
      SKYLUT_MEMBER(mie_g, 1),
      SKYLUT_MEMBER(mie_phase_model, 1),
      SKYLUT_MEMBER(sun_angular_radius_rad, 1),
      SKYLUT_MEMBER(mu_s_min, 1),
      SKYLUT_MEMBER(transmittance_size_mu, 1),
      SKYLUT_MEMBER(transmittance_size_r, 1),
      SKYLUT_MEMBER(scattering_size_r, 1),
      SKYLUT_MEMBER(scattering_size_mu, 1),
      SKYLUT_MEMBER(scattering_size_mu_s, 1),
      SKYLUT_MEMBER(scattering_size_nu, 1),
      SKYLUT_MEMBER(has_rayleigh, 1),
      SKYLUT_MEMBER(has_mie, 1),
      SKYLUT_MEMBER(scattering_has_rayleigh, 1),
      SKYLUT_MEMBER(scattering_altitude_min_m, 1),
      SKYLUT_MEMBER(scattering_altitude_max_m, 1),
      SKYLUT_MEMBER(scattering_x_mu_s_lo, 1),
      SKYLUT_MEMBER(scattering_x_mu_s_hi, 1),
      SKYLUT_MEMBER(scattering_has_mie, 1),
      SKYLUT_MEMBER(scattering_rho_min_m, 1),
      SKYLUT_MEMBER(scattering_rho_max_m, 1),
      SKYLUT_MEMBER(absorption_inverse_scale_height_per_m, 1),
      SKYLUT_MEMBER(sun_cos_angular_radius, 1),
      SKYLUT_MEMBER(sun_disc_inverse_solid_angle_per_sr, 1),
      SKYLUT_MEMBER(absorption_tent_center_m, 1),
      SKYLUT_MEMBER(absorption_tent_inverse_half_width_per_m, 1),
      SKYLUT_MEMBER(absorption_extinction_per_m, 3),
      SKYLUT_MEMBER(has_absorption, 1),
      SKYLUT_MEMBER(scattering_has_multiple, 1),
      SKYLUT_MEMBER(multiple_mu_s_lo, 1),
      SKYLUT_MEMBER(multiple_mu_s_hi, 1),
      SKYLUT_MEMBER(reserved_0, 1),
  };
#undef SKYLUT_MEMBER
  return layout;
}

std::vector<lut_formats::ParamsMember> params_members(const SkylutParamsBlock& block) {
  float floats[sizeof(SkylutParamsBlock) / sizeof(float)];
  std::memcpy(floats, &block, sizeof block);
  std::vector<lut_formats::ParamsMember> out;
  for (const ParamsMemberLayout& m : params_layout()) {
    lut_formats::ParamsMember member{m.name, {}};
    for (int i = 0; i < m.floats; ++i) member.values.push_back(floats[m.offset_floats + i]);  // exact: float -> double
    out.push_back(std::move(member));
  }
  return out;
}

std::vector<std::uint8_t> params_std140_bytes(const SkylutParamsBlock& block) {
  static_assert(std::endian::native == std::endian::little, "the block's bytes are little-endian floats");
  std::vector<std::uint8_t> out(sizeof block);
  std::memcpy(out.data(), &block, sizeof block);
  return out;
}

namespace {
constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
}

std::string base64_encode(const std::vector<std::uint8_t>& bytes) {
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::uint32_t a = bytes[i];
    const std::uint32_t b = i + 1 < bytes.size() ? bytes[i + 1] : 0;
    const std::uint32_t c = i + 2 < bytes.size() ? bytes[i + 2] : 0;
    const std::uint32_t triple = (a << 16) | (b << 8) | c;
    out += kAlphabet[(triple >> 18) & 63];
    out += kAlphabet[(triple >> 12) & 63];
    out += i + 1 < bytes.size() ? kAlphabet[(triple >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? kAlphabet[triple & 63] : '=';
  }
  return out;
}

std::vector<std::uint8_t> base64_decode(std::string_view text) {
  if (text.size() % 4 != 0)
    throw std::invalid_argument("base64: length " + std::to_string(text.size()) + " is not a multiple of 4");
  std::vector<std::uint8_t> out;
  for (std::size_t i = 0; i < text.size(); i += 4) {
    std::uint32_t triple = 0;
    int padding = 0;
    for (std::size_t j = 0; j < 4; ++j) {
      const char ch = text[i + j];
      const char* at = ch == '\0' ? nullptr : std::strchr(kAlphabet, ch);
      std::uint32_t v = 0;
      if (ch == '=' && i + 4 == text.size() && j >= 2) {
        ++padding;
      } else if (at && padding == 0) {
        v = static_cast<std::uint32_t>(at - kAlphabet);
      } else {
        throw std::invalid_argument("base64: character " + std::to_string(i + j) + " ('" + std::string(1, ch) +
                                    "') is not in the base64 alphabet");
      }
      triple = (triple << 6) | v;
    }
    out.push_back(static_cast<std::uint8_t>(triple >> 16));
    if (padding < 2) out.push_back(static_cast<std::uint8_t>((triple >> 8) & 255));
    if (padding < 1) out.push_back(static_cast<std::uint8_t>(triple & 255));
  }
  return out;
}

void set_manifest_params(lut_formats::Manifest& manifest, const SkylutParamsBlock& block) {
  manifest.params = params_members(block);
  manifest.params_std140_base64 = base64_encode(params_std140_bytes(block));
}

}  // namespace skylut::runtime_cpp
