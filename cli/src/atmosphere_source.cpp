#include "skylut/cli_commands.hpp"

namespace skylut::cli {

Atmosphere load_atmosphere(const AtmosphereSource& source) {
  if (!source.preset.empty() && !source.file.empty())
    throw InputError("give either --preset or --atmosphere, not both");
  if (!source.preset.empty()) return preset_atmosphere(source.preset);
  if (!source.file.empty()) return load_atmosphere_file(source.file);
  throw InputError("no atmosphere given: use --preset NAME (see `skylut presets`) or "
                   "--atmosphere FILE");
}

}  // namespace skylut::cli
