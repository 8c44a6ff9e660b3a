// The pieces behind bake_to_directory's guarantee (docs/lut_format.md "Atomicity"): the lock on
// the target, the fresh sibling directory the bake writes into, the atomic swap that commits
// it, and the fault injection that tests every step of that write phase.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace skylut::generator::detail {

// An exclusive flock(2) on PARENT/.NAME.lock for the target PARENT/NAME, held for the object's
// life (the kernel drops it when the process dies, however it dies). The lock file holds the
// holder's PID, so a refused bake can name the other one. The file stays: removing a lock file
// races with a bake that has opened it but not locked it yet.
class BakeLock {
 public:
  // wait: block until the other bake is done; otherwise throw lut_formats::LutError naming it.
  BakeLock(const std::filesystem::path& target, bool wait);
  ~BakeLock();
  BakeLock(const BakeLock&) = delete;
  BakeLock& operator=(const BakeLock&) = delete;

 private:
  int fd_ = -1;
};

// Commits `fresh` (a complete directory next to `target`) as `target`: one rename(2) when
// `target` does not exist, else one renameat2(RENAME_EXCHANGE) so a reader sees the old or the
// new directory, never a mix; where the filesystem has no exchange (EINVAL), the old directory
// is renamed aside first (a reader may then briefly find no directory, never a mixed one).
// Afterwards the old directory is removed. Throws std::system_error.
void commit_directory(const std::filesystem::path& fresh, const std::filesystem::path& target);

// Removes the temporaries that dead bakes left next to `target` (PARENT/.NAME.tmp-PID-N) and
// the writers' temporaries inside it (.FILE.tmp-PID-N); restores PARENT/.NAME.old-PID-N over a
// missing target (a fallback commit killed between its two renames). Returns what it removed.
std::vector<std::filesystem::path> clean_stale_temporaries(const std::filesystem::path& target);

// The absolute path a bake or an export of `dir` replaces (a symlink's target); throws
// lut_formats::LutError for a path with no parent to hold the swap ("/", ".").
std::filesystem::path target_path(const std::filesystem::path& dir);
// A fresh empty PARENT/.NAME.tmp-PID-N next to `target` (creating it is the writability
// check); throws lut_formats::LutError naming `dir`.
std::filesystem::path create_fresh_directory(const std::filesystem::path& target, const std::filesystem::path& dir);
// Removes the fresh directory on the way out unless the commit happened.
struct RemoveUnlessCommitted {
  const std::filesystem::path& path;
  bool committed = false;
  ~RemoveUnlessCommitted();
};

// The name the fallback commit gives the old directory while it swaps.
std::filesystem::path aside_path_for(const std::filesystem::path& target);

// Fault injection for the write phase's tests, from SKYLUT_FAULT_INJECT (read once):
// "write:N" aborts the process (SIGABRT, no cleanup runs: like kill -9) at the Nth call,
// "enospc:N" throws std::system_error(ENOSPC) there (a full disk). Unset: does nothing.
// `step` names the point in the message printed before the fault.
void fault_point(const char* step);
// SKYLUT_FAULT_INJECT starting "no-exchange" ("no-exchange" or "no-exchange,write:N"): the
// commit takes the path of a filesystem without RENAME_EXCHANGE.
bool exchange_disabled();

}  // namespace skylut::generator::detail
