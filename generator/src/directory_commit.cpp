// commit_directory and clean_stale_temporaries (bake_target.hpp): replacing a whole baked
// directory at once, and clearing what interrupted bakes left behind.
#include <atomic>
#include <cerrno>
#include <string>
#include <system_error>

#include <fcntl.h>
#include <sys/syscall.h>
#include <unistd.h>

#include "bake_target.hpp"
#include "skylut/lut_formats/atomic_file.hpp"

#ifndef RENAME_EXCHANGE
#define RENAME_EXCHANGE (1 << 1)  // linux/fs.h: exchange source and destination
#endif

namespace skylut::generator::detail {
namespace fs = std::filesystem;

namespace {
std::atomic<unsigned long> g_aside_counter{0};

// renameat2(2) by its system call number (glibc wrappers are recent); -1 with errno on failure.
int exchange_paths(const fs::path& a, const fs::path& b) {
  if (exchange_disabled()) {
    errno = EINVAL;  // what renameat2 returns on a filesystem without the flag
    return -1;
  }
#ifdef SYS_renameat2
  return static_cast<int>(::syscall(SYS_renameat2, AT_FDCWD, a.c_str(), AT_FDCWD, b.c_str(), RENAME_EXCHANGE));
#else
  errno = ENOSYS;
  return -1;
#endif
}

void throw_errno(const std::string& what) { throw std::system_error(errno, std::generic_category(), what); }
}  // namespace

fs::path aside_path_for(const fs::path& target) {
  std::string name = ".";
  name += target.filename().string();
  name += ".old-" + std::to_string(::getpid()) + "-" + std::to_string(g_aside_counter.fetch_add(1));
  return target.parent_path() / name;
}

void commit_directory(const fs::path& fresh, const fs::path& target) {
  const fs::path parent = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  std::error_code ec;
  fs::path old;  // where the replaced directory is once the new one is in place
  if (!fs::exists(fs::symlink_status(target, ec))) {
    if (::rename(fresh.c_str(), target.c_str()) != 0) throw_errno("rename " + fresh.string() + " -> " + target.string());
  } else if (exchange_paths(fresh, target) == 0) {
    old = fresh;  // the exchange left the old directory under the fresh one's name
  } else if (errno == EINVAL || errno == ENOSYS || errno == ENOTSUP) {
    // No RENAME_EXCHANGE on this filesystem: old aside, new in, old removed. A crash between
    // the two renames leaves the old directory under the aside name; the next bake restores it.
    old = aside_path_for(target);
    if (::rename(target.c_str(), old.c_str()) != 0) throw_errno("rename " + target.string() + " -> " + old.string());
    fault_point("fallback commit: old directory renamed aside");
    if (::rename(fresh.c_str(), target.c_str()) != 0) {
      const int e = errno;
      (void)::rename(old.c_str(), target.c_str());
      throw std::system_error(e, std::generic_category(), "rename " + fresh.string() + " -> " + target.string());
    }
  } else {
    throw_errno("renameat2(RENAME_EXCHANGE) " + fresh.string() + " <-> " + target.string());
  }
  lut_formats::fsync_directory(parent);
  try {
    fault_point("committed, old directory not yet removed");
  } catch (const std::system_error&) {
    // An injected full disk here is moot: the commit is done and removing needs no space.
  }
  // The table is committed: failing to remove the old copy must not fail the bake (the next
  // bake removes it, `skylut check` reports it).
  if (!old.empty()) fs::remove_all(old, ec);
}

std::vector<fs::path> clean_stale_temporaries(const fs::path& target) {
  std::vector<fs::path> removed;
  std::error_code ec;
  for (const fs::path& stale : lut_formats::stale_temporaries(target)) {
    const std::string name = stale.filename().string();
    const bool aside = stale.parent_path() == target.parent_path() && name.find(".old-") != std::string::npos;
    if (aside && !fs::exists(fs::symlink_status(target, ec))) {
      // A fallback commit died between its renames: the aside copy is the last good table.
      if (::rename(stale.c_str(), target.c_str()) == 0) continue;
    }
    fs::remove_all(stale, ec);
    if (!ec) removed.push_back(stale);
  }
  return removed;
}

}  // namespace skylut::generator::detail
