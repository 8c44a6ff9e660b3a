#include "skylut/cli/cli_commands.hpp"

namespace skylut::cli {

atmosphere::Atmosphere load_atmosphere(const AtmosphereSource& source) {
  if (!source.preset.empty() && !source.file.empty())
    throw InputError("give either --preset or --atmosphere, not both");
  if (!source.preset.empty()) return atmosphere::preset_atmosphere(source.preset);
  if (!source.file.empty()) return atmosphere::load_atmosphere_file(source.file);
  throw InputError("no atmosphere given: use --preset NAME (see `skylut presets`) or "
                   "--atmosphere FILE");
}

}  // namespace skylut::cli
