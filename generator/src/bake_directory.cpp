// Baking into a directory without ever losing a good table (docs/lut_format.md "Atomicity"):
// everything is validated and the directory locked before any work, the tables are written into
// a fresh sibling directory, and that directory replaces the old one by one atomic swap.
#include <cerrno>
#include <optional>
#include <cstdio>
#include <cstring>
#include <map>
#include <string>
#include <system_error>

#include <sys/stat.h>
#include <unistd.h>

#include "bake_target.hpp"
#include "verify_baked.hpp"
#include "skylut/lut_formats/atomic_file.hpp"
#include "skylut/runtime_cpp/params_export.hpp"

#include "skylut/generator/generator.hpp"
#include "skylut/version.hpp"

namespace skylut::generator {
namespace fs = std::filesystem;

namespace {
// A table left in the directory by another bake would make it inconsistent once the manifest
// lists it next to the new one: it must be of the same atmosphere, generator version and
// quadrature rule, or the bake is refused before any work. Returns its sample count (0 if
// there is no such table).
int kept_table_samples(const fs::path& dir, const char* file, const std::string& atmosphere_json,
                       const char* quadrature, const std::string& profile_json) {
  const fs::path p = dir / file;
  std::error_code ec;
  if (!fs::exists(p, ec)) return 0;
  lut_formats::TableMetadata meta;
  try {
    meta = lut_formats::read_table_metadata(p);
  } catch (const lut_formats::LutError& e) {
    throw lut_formats::LutError(p.string() + " is not a valid skylut table (" + e.what() +
                        "); remove it or bake it too (--tables)");
  }
  const char* what = meta.atmosphere_json != atmosphere_json   ? "another atmosphere"
                     : meta.generator_version != kVersion       ? "another skylut version"
                     : meta.quadrature != quadrature            ? "another quadrature rule"
                     : !lut_formats::compatible_profiles(meta.profile_json, profile_json) ? "another scene profile"
                                                                : nullptr;
  if (what)
    throw lut_formats::LutError(p.string() + " was baked for " + std::string(what) +
                        "; remove it or bake it too (--tables) so the directory stays consistent");
  return meta.samples;
}

// The kept scattering files' sample count (Rayleigh's first, then Mie's: the first error named is
// always the same file). A schema 1 scattering.exr cannot be kept beside new tables: refused.
int kept_scattering_samples_of(const fs::path& dir, const std::string& atmosphere_json,
                               const std::string& profile_json) {
  std::error_code ec;
  if (fs::exists(dir / lut_formats::kScatteringFile, ec))
    throw lut_formats::LutError((dir / lut_formats::kScatteringFile).string() +
                                " is a schema 1 table (Rayleigh and Mie in one file), which this version cannot keep "
                                "beside new tables; bake it too (--tables transmittance,scattering)");
  const int rayleigh = kept_table_samples(dir, lut_formats::kScatteringRayleighFile, atmosphere_json,
                                          kQuadratureRule, profile_json);
  const int mie = kept_table_samples(dir, lut_formats::kScatteringMieFile, atmosphere_json, kQuadratureRule,
                                     profile_json);
  const int multiple = kept_table_samples(dir, lut_formats::kScatteringMultipleFile, atmosphere_json,
                                          kQuadratureRule, profile_json);
  return rayleigh ? rayleigh : mie ? mie : multiple;
}
}  // namespace

namespace {
std::string bytes_text(std::uint64_t bytes) {
  char text[64];
  std::snprintf(text, sizeof text, "%.1f MiB", double(bytes) / (1024.0 * 1024.0));
  return std::to_string(bytes) + " bytes (" + text + ")";
}

// DIR as the swap needs it: no trailing separator, a symbolic link replaced by what it names
// (the swap must replace the directory, not the link).

// The files of DIR the new directory keeps: kept tables (--tables), and whatever else the user
// stored there (a bake replaces the tables, not the user's files). Hard links, since files in a
// baked directory are never changed in place; a copy where linking is refused.
void carry_over(const fs::path& old_dir, const fs::path& fresh, const BakeOptions& options) {
  std::error_code ec;
  if (!fs::is_directory(old_dir, ec)) return;
  for (const auto& entry : fs::directory_iterator(old_dir)) {
    const std::string name = entry.path().filename().string();
    if (name == lut_formats::kManifestFile || lut_formats::temporary_owner_pid(name) > 0) continue;
    if ((name == lut_formats::kTransmittanceFile && options.transmittance) ||
        ((name == lut_formats::kScatteringRayleighFile || name == lut_formats::kScatteringMieFile ||
          name == lut_formats::kScatteringMultipleFile) &&
         options.scattering) ||
        name == lut_formats::kScatteringFile)  // schema 1's: not part of this layout
      continue;
    if (!entry.is_regular_file(ec) || entry.is_symlink(ec)) {
      if (entry.is_symlink(ec)) fs::copy_symlink(entry.path(), fresh / name);
      else throw lut_formats::LutError(entry.path().string() + ": not a regular file; a bake replaces the whole "
                                       "directory and keeps only files: move it out of the output directory");
      continue;
    }
    fs::create_hard_link(entry.path(), fresh / name, ec);
    if (ec) fs::copy_file(entry.path(), fresh / name);
    detail::fault_point("file carried over from the old directory");
  }
}
// The tables the fresh directory holds, as a reader of its files sees them (a half table's
// values rounded to half; kept tables read back), checked against the reference.
lut_formats::Verification verify_fresh_tables(const atmosphere::Atmosphere& atmosphere, const fs::path& fresh,
                                              BakedTables& baked, const DirectoryBakeOptions& directory,
                                              const BakeProgress& progress) {
  // A table written now is taken from memory (the sampler holds the only copy); one kept from
  // DIR (--tables) is read back from the fresh directory.
  auto table = [&](std::optional<lut_formats::Table>& in_memory, const char* file) -> std::optional<lut_formats::Table> {
    if (in_memory) {
      lut_formats::Table t = std::move(*in_memory);
      in_memory.reset();
      return t;
    }
    std::error_code ec;
    if (fs::exists(fresh / file, ec)) return lut_formats::read_table(fresh / file);
    return std::nullopt;
  };
  std::optional<lut_formats::Table> transmittance = table(baked.transmittance, lut_formats::kTransmittanceFile);
  std::optional<lut_formats::Table> scattering;
  if (baked.scattering) {
    scattering = std::move(*baked.scattering);
    baked.scattering.reset();
  } else {  // kept: its component files, merged as the samplers hold them
    const std::optional<lut_formats::Table> rayleigh = table(baked.scattering, lut_formats::kScatteringRayleighFile);
    const std::optional<lut_formats::Table> mie = table(baked.scattering, lut_formats::kScatteringMieFile);
    const std::optional<lut_formats::Table> multiple = table(baked.scattering, lut_formats::kScatteringMultipleFile);
    if (rayleigh || mie || multiple)
      scattering = lut_formats::merge_scattering_parts(rayleigh ? &*rayleigh : nullptr, mie ? &*mie : nullptr,
                                                       multiple ? &*multiple : nullptr, fresh.string());
  }
  lut_formats::Verification v =
      detail::verify_baked_tables(atmosphere, std::move(transmittance), std::move(scattering), directory, progress);
  if (directory.max_error_pct) {
    const bool radiance = v.radiance.has_value();
    const double p99_pct = 100.0 * detail::judged_p99(v);
    if (!(p99_pct <= *directory.max_error_pct)) {
      char text[400];
      std::snprintf(text, sizeof text,
                    "the verified %s p99 is %.4g %% over %llu geometries (%llu from the twilight set), above "
                    "--max-error %.4g %%; worst %.4g %% at %.1f m, view zenith %.4f deg, sun zenith %.3f deg, "
                    "azimuth %.1f deg: nothing was written",
                    radiance ? "radiance" : "transmittance", p99_pct,
                    static_cast<unsigned long long>(v.samples), static_cast<unsigned long long>(v.twilight_samples),
                    *directory.max_error_pct, 100.0 * v.worst_error, v.worst_altitude_m, v.worst_view_zenith_deg,
                    v.worst_sun_zenith_deg, v.worst_azimuth_deg);
      throw VerificationFailed(text, std::move(v));
    }
  }
  return v;
}

}  // namespace

BakeTiming bake_to_directory(const atmosphere::Atmosphere& atmosphere, const BakeOptions& options,
                             const fs::path& dir, const BakeProgress& progress,
                             const DirectoryBakeOptions& directory) {
  // 1. Everything that can be refused is refused before any work.
  validate_bake_options(options);
  // The profile is recorded in the tables and the manifest and read back by `check`: it must
  // parse now (its sizes within what a profile allows), not after the bake.
  if (!options.profile_json.empty()) {
    try {
      (void)scene_profiles::parse_profile_json(options.profile_json, "the bake's profile");
    } catch (const scene_profiles::ProfileError& e) {
      throw std::invalid_argument(e.what());
    }
  }
  const std::uint64_t limit = directory.max_bytes ? directory.max_bytes : default_max_bake_bytes();
  const std::uint64_t needed = estimate_bake_bytes(options);
  if (needed > limit)
    throw std::invalid_argument("the bake needs about " + bytes_text(needed) + " of memory; --max-bytes allows " +
                                bytes_text(limit) + (directory.max_bytes ? "" : " (half the physical memory)") +
                                ": bake smaller tables (--size-transmittance, --size-scattering) or raise --max-bytes");
  const std::string atmosphere_json = atmosphere::atmosphere_to_json(atmosphere);

  // 2. The target: its parent created, locked, cleared of dead bakes' temporaries.
  const fs::path target = detail::target_path(dir);
  std::error_code ec;
  fs::create_directories(target.parent_path(), ec);
  if (ec) throw lut_formats::LutError(dir.string() + ": cannot create the output directory's parent: " + ec.message());
  if (fs::exists(target, ec) && !fs::is_directory(target, ec))
    throw lut_formats::LutError(dir.string() + ": exists and is not a directory; expected a baked directory or a new name");
  const detail::BakeLock lock(target, directory.wait);
  (void)detail::clean_stale_temporaries(target);
  const int kept_transmittance_samples =
      options.transmittance ? 0 : kept_table_samples(target, lut_formats::kTransmittanceFile, atmosphere_json, kQuadratureRule, options.profile_json);
  const int kept_scattering_samples =
      options.scattering ? 0 : kept_scattering_samples_of(target, atmosphere_json, options.profile_json);

  // 3. The fresh directory: creating it is the writability check, before the kernels run.
  const fs::path fresh = detail::create_fresh_directory(target, dir);
  detail::RemoveUnlessCommitted cleanup{fresh};

  BakedTables baked;
  // 4. The write phase, into the fresh directory; a fault at any step leaves DIR as it was.
  try {
    detail::fault_point("fresh directory created");
    // Before the kernels: a subdirectory in DIR is refused before any work.
    carry_over(target, fresh, options);
    const OpenClGenerator generator(options.device);
    baked = generator.bake(atmosphere, options, progress);
    lut_formats::WriteOptions write{options.compression};
    // The fresh directory is fsynced once before the commit, which covers every rename in it.
    write.directory_sync = lut_formats::DirectorySync::by_caller;
    // One file per table and scattering component, written side by side; the manifest takes
    // their sizes, hashes and metadata from `written` instead of reading them back.
    detail::fault_point("writing the table files");
    const std::map<std::string, lut_formats::WrittenFile> written = lut_formats::write_table_files(
        fresh, baked.transmittance ? &*baked.transmittance : nullptr, baked.scattering ? &*baked.scattering : nullptr,
        write, [](const std::string& file) { detail::fault_point((file + " written").c_str()); });
    detail::fault_point("table files written");

    // The verification, before the manifest: a bake refused by --max-error writes nothing.
    if (directory.verify_samples > 0)
      baked.timing.verification = verify_fresh_tables(atmosphere, fresh, baked, directory, progress);
    detail::fault_point("tables verified");

    lut_formats::Manifest base;
    base.generator_version = kVersion;
    base.atmosphere_json = atmosphere_json;
    base.quadrature = kQuadratureRule;
    // The profile, its tables being what the directory now holds (baked now or kept).
    base.profile_json = options.profile_json;
    if (!options.profile_json.empty()) {
      scene_profiles::SceneProfile p = scene_profiles::parse_profile_json(options.profile_json, "the bake's profile");
      p.transmittance = options.transmittance || kept_transmittance_samples > 0;
      p.scattering = options.scattering || kept_scattering_samples > 0;
      base.profile_json = scene_profiles::profile_to_json(p);
    }
    // A table kept from an earlier bake keeps its own sample count in the manifest.
    base.transmittance_samples = options.transmittance ? options.transmittance_samples : kept_transmittance_samples;
    base.scattering_samples = options.scattering ? options.scattering_samples : kept_scattering_samples;
    base.warnings = baked.timing.warnings;  // recorded, so that info and check can show them
    base.verification = baked.timing.verification;
    // The parameter block of the tables the directory now holds (baked now or kept), as the
    // engine-table loader computes it, for engines without C++.
    {
      std::optional<lut_formats::TableMetadata> t, s;
      // A table written now is described from memory; one kept from DIR from its header.
      auto metadata_of = [&](const char* file) -> std::optional<lut_formats::TableMetadata> {
        if (const auto it = written.find(file); it != written.end() && it->second.meta) return it->second.meta;
        if (fs::exists(fresh / file)) return lut_formats::read_table_metadata(fresh / file);
        return std::nullopt;
      };
      t = metadata_of(lut_formats::kTransmittanceFile);
      for (const char* file : {lut_formats::kScatteringRayleighFile, lut_formats::kScatteringMieFile,
                               lut_formats::kScatteringMultipleFile}) {
        const std::optional<lut_formats::TableMetadata> part = metadata_of(file);
        if (!part) continue;
        const bool rayleigh = (s && s->rayleigh) || part->rayleigh, mie = (s && s->mie) || part->mie,
                   multiple = (s && s->multiple) || part->multiple;
        const std::string method = part->multiple ? part->multiple_scattering : s ? s->multiple_scattering : "none";
        s = *part;
        s->rayleigh = rayleigh;
        s->mie = mie;
        s->multiple = multiple;
        s->multiple_scattering = method;
      }
      runtime_cpp::set_manifest_params(
          base, runtime_cpp::make_params_block(atmosphere, t ? &*t : nullptr, s ? &*s : nullptr));
    }
    detail::fault_point("writing skylut.json");
    lut_formats::write_manifest(fresh, base, written);
    detail::fault_point("skylut.json written");
    lut_formats::fsync_directory(fresh);

    // 5. The commit: one swap.
    detail::commit_directory(fresh, target);
    cleanup.committed = true;
  } catch (const std::system_error& e) {
    throw lut_formats::LutError(dir.string() + ": the bake could not be written (" + e.what() +
                                "); the directory is as it was");
  }
  return baked.timing;
}

namespace detail {

fs::path target_path(const fs::path& dir) {
  std::error_code ec;
  fs::path target = fs::absolute(dir, ec).lexically_normal();
  if (target.filename().empty()) target = target.parent_path();
  if (fs::is_symlink(target, ec)) target = fs::canonical(target, ec);
  if (ec || target.empty() || target.filename() == "." || target.filename() == "..")
    target = fs::weakly_canonical(fs::absolute(dir), ec);
  if (target.filename().empty() || target == target.root_path())
    throw lut_formats::LutError(dir.string() + ": not a directory a bake can replace; name a directory DIR (its parent holds the swap)");
  return target;
}

fs::path create_fresh_directory(const fs::path& target, const fs::path& dir) {
  for (int attempt = 0;; ++attempt) {
    const fs::path candidate = lut_formats::temporary_path_for(target);
    if (::mkdir(candidate.c_str(), 0755) == 0) return candidate;
    if (errno != EEXIST || attempt > 100)
      throw lut_formats::LutError(dir.string() + ": cannot write the output directory (creating " +
                                  candidate.string() + "): " + std::strerror(errno));
  }
}

RemoveUnlessCommitted::~RemoveUnlessCommitted() {
  std::error_code ignored;
  if (!committed) fs::remove_all(path, ignored);
}

}  // namespace detail
}  // namespace skylut::generator
