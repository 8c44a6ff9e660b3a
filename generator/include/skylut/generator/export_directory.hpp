// `skylut export DIR --format raw|exr-rgb --out OUT [--half]` (docs/cli.md "export"): a baked
// directory rewritten for engines that load neither skylut's C++ nor OpenEXR, committed as
// atomically as a bake (a fresh sibling directory swapped in; docs/lut_format.md "Atomicity").
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace skylut::generator {

enum class ExportFormat {
  raw,      // one .bin per texture, as the runtime uploads it (RGBA, x fastest), + skylut.json
  exr_rgb,  // the plain-channel EXR files and their manifest: a baked directory (skylut check)
};
// "raw" / "exr-rgb"; parse_export_format throws std::invalid_argument naming the allowed ones.
const char* to_string(ExportFormat format);
ExportFormat parse_export_format(const std::string& text);

struct ExportOptions {
  ExportFormat format = ExportFormat::raw;
  // raw: every texture float16 (IEEE binary16, round to nearest even) instead of float32.
  // exr-rgb: the scattering files HALF; transmittance stays FLOAT (the format refuses half
  // optical depth, docs/lut_format.md).
  bool half = false;
  bool wait = false;  // wait for another export or bake of OUT instead of failing
};

// One written file of an export, as OUT/skylut.json lists it.
struct ExportedFile {
  std::string name;  // "transmittance", "scattering_rayleigh", "scattering_mie" (raw); EXR: the table key
  std::string file;  // relative to OUT
  std::uintmax_t bytes = 0;
  std::string sha256;  // hex, of the whole file (what sha256sum prints)
};

// Validates DIR like `skylut check`, writes OUT (replacing an earlier export or bake there as a
// whole), and returns what it wrote. `progress` gets one line per file. Throws
// lut_formats::LutError (bad input, unwritable OUT) leaving OUT as it was.
std::vector<ExportedFile> export_directory(const std::filesystem::path& dir, const std::filesystem::path& out,
                                           const ExportOptions& options,
                                           const std::function<void(const std::string&)>& progress = {});

// The version of OUT/skylut.json for the raw format (`skylut_export_version`).
inline constexpr int kRawExportVersion = 1;

}  // namespace skylut::generator
