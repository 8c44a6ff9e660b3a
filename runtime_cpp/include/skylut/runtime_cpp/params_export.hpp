// The parameter block for engines without C++ (docs/lut_format.md "Manifest"): every member of
// `struct SkylutParams` by its GLSL name with the value load_engine_tables computes, and the
// block's exact std140 bytes in base64. The manifest of a bake carries both (`params`,
// `params_std140_base64`); `skylut info --params` and `skylut export` print and write them.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "skylut/lut_formats/lut_file.hpp"
#include "skylut/runtime_cpp/engine_tables.hpp"

namespace skylut::runtime_cpp {

// One member of SkylutParams: its GLSL name, its number of floats (1: float, 3: vec3) and its
// offset in the block, in floats (bytes / 4).
struct ParamsMemberLayout {
  const char* name;
  int floats;
  int offset_floats;
};
// Every member in block order.
const std::vector<ParamsMemberLayout>& params_layout();

// The block's members with their values, in block order (lut_formats::Manifest::params).
std::vector<lut_formats::ParamsMember> params_members(const SkylutParamsBlock& block);
// The block's bytes (its std140 layout: the C++ struct as it is), little-endian floats.
std::vector<std::uint8_t> params_std140_bytes(const SkylutParamsBlock& block);

// RFC 4648 base64 (the standard alphabet, '=' padding) and its inverse; the inverse throws
// std::invalid_argument naming the first character that is not base64.
std::string base64_encode(const std::vector<std::uint8_t>& bytes);
std::vector<std::uint8_t> base64_decode(std::string_view text);

// Fills manifest.params and manifest.params_std140_base64 from the block.
void set_manifest_params(lut_formats::Manifest& manifest, const SkylutParamsBlock& block);

}  // namespace skylut::runtime_cpp
