// `skylut bake` never loses a table (docs/lut_format.md "Atomicity"), through the executable: a
// crash at every step of the write phase (SKYLUT_FAULT_INJECT=write:N aborts there, like kill -9)
// and a full disk at every step (enospc:N) leave the directory valid with the old or the new
// tables; two bakes of one directory are ordered by its lock; every size and the memory
// estimate are refused before any work; a directory that cannot be written is noticed first.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <sys/file.h>
#include <sys/mount.h>
#include <sys/stat.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "cli_harness.hpp"

namespace {
namespace fs = std::filesystem;
using skylut::test::entries;
using skylut::test::snapshot;

using skylut::test::CmdResult;
using skylut::test::contains;
using skylut::test::slurp;

const std::string& kSmall = skylut::test::kSmallBake;
// A device name no machine has: an error about it means the bake got as far as the device.
const std::string kNoDevice = " --device no-such-opencl-device";

class CliBakeAtomic : public skylut::test::CliTest {
 protected:
  CmdResult bake(const fs::path& out, const std::string& args, const std::string& env = "") {
    return run_shell(env + " '" + std::string(SKYLUT_EXE) + "' bake -q --out '" + out.string() + "' " + args);
  }
  CmdResult check(const fs::path& dir) { return run("check '" + dir.string() + "'"); }
  // Names next to the output: the lock file and the output itself only, once no bake runs.
  std::set<std::string> around(const fs::path& out) {
    std::set<std::string> names;
    std::string hidden = ".";  // appended: GCC 12 reports a false -Wrestrict for "." + std::string
    hidden += out.filename().string();
    for (const auto& name : entries(out.parent_path()))
      if (name.rfind(hidden, 0) == 0 || name == out.filename()) names.insert(name);
    return names;
  }
};

// A crash at each step of the write phase of a bake of another atmosphere over a good
// directory: `check` passes after every one, with exactly the old files or the new table.
// The loop ends at the first N past the last step (the bake then completes, exit 0).
TEST_F(CliBakeAtomic, CrashAtEveryWriteStepLeavesTheOldOrTheNewDirectory) {
  REQUIRE_OPENCL();
  const fs::path out = dir_ / "lut";
  ASSERT_EQ(bake(out, "--preset earth" + kSmall).exit_code, 0);
  const auto old_files = snapshot(out);
  // The new content: the same bake into a fresh directory (bakes are byte-reproducible).
  const fs::path reference = dir_ / "reference";
  ASSERT_EQ(bake(reference, "--preset seed" + kSmall).exit_code, 0);
  const auto new_files = snapshot(reference);
  int faults = 0;
  bool reported_stale = false;
  for (int n = 1; n <= 40; ++n) {
    const CmdResult r = bake(out, "--preset seed" + kSmall, "SKYLUT_FAULT_INJECT=write:" + std::to_string(n));
    const CmdResult c = check(out);
    ASSERT_EQ(c.exit_code, 0) << "after a crash at write step " << n << ": " << c.err;
    if (r.exit_code == 0) break;
    ++faults;
    // sh reports a child killed by SIGABRT as 128 + 6.
    EXPECT_EQ(r.exit_code, 134) << "step " << n << ": " << r.err;
    EXPECT_TRUE(contains(r.err, "fault at write step " + std::to_string(n))) << r.err;
    const auto now = snapshot(out);
    EXPECT_TRUE(now == old_files || now == new_files) << "step " << n << ": a mix of the old and the new directory";
    reported_stale = reported_stale || contains(c.out, "stale temporary");
  }
  // fresh directory, transmittance, before/after scattering, before/after the manifest, after the
  // commit: 7 steps (bake_directory.cpp); fewer would mean the loop skipped the write phase.
  EXPECT_GE(faults, 7);
  EXPECT_TRUE(reported_stale) << "check never reported a dead bake's temporary";
  // The completed bake holds the new atmosphere, and removed every dead bake's temporary.
  EXPECT_TRUE(snapshot(out) == new_files);
  const CmdResult c = check(out);
  EXPECT_EQ(c.exit_code, 0) << c.err;
  EXPECT_FALSE(contains(c.out, "stale")) << c.out;
  EXPECT_EQ(around(out), (std::set<std::string>{".lut.lock", "lut"}));
}

// The same for a bake that keeps a table (--tables transmittance): the kept scattering files and
// a user's own file are carried into the new directory, and a crash while carrying them
// leaves the old directory whole.
TEST_F(CliBakeAtomic, CrashWhileKeepingATableLeavesTheDirectoryValid) {
  REQUIRE_OPENCL();
  const fs::path out = dir_ / "lut";
  ASSERT_EQ(bake(out, "--preset earth" + kSmall).exit_code, 0);
  std::ofstream(out / "notes.txt") << "the user's file\n";
  const std::string rayleigh = slurp(out / "scattering_rayleigh.exr"), mie = slurp(out / "scattering_mie.exr");
  int faults = 0;
  for (int n = 1; n <= 40; ++n) {
    const CmdResult r = bake(out, "--preset earth --tables transmittance --size-transmittance 32x16 --transmittance-samples 32",
                             "SKYLUT_FAULT_INJECT=write:" + std::to_string(n));
    const CmdResult c = check(out);
    ASSERT_EQ(c.exit_code, 0) << "after a crash at write step " << n << ": " << c.err;
    EXPECT_EQ(slurp(out / "notes.txt"), "the user's file\n") << "step " << n;
    EXPECT_TRUE(slurp(out / "scattering_rayleigh.exr") == rayleigh) << "step " << n;
    EXPECT_TRUE(slurp(out / "scattering_mie.exr") == mie) << "step " << n;
    if (r.exit_code == 0) break;
    ++faults;
  }
  // 3 carried files + fresh, transmittance, manifest (2), commit.
  EXPECT_GE(faults, 8);
  EXPECT_TRUE(contains(run("info '" + (out / "transmittance.exr").string() + "'").out, "32"));
}

// A full disk (ENOSPC) at each step: exit 2 naming it, the directory exactly as it was, and no
// temporary left behind (the failed bake removes its own).
TEST_F(CliBakeAtomic, DiskFullAtEveryStepLeavesTheDirectoryAsItWas) {
  REQUIRE_OPENCL();
  const fs::path out = dir_ / "lut";
  ASSERT_EQ(bake(out, "--preset earth" + kSmall).exit_code, 0);
  const auto before = snapshot(out);
  int faults = 0;
  for (int n = 1; n <= 40; ++n) {
    const CmdResult r = bake(out, "--preset seed" + kSmall, "SKYLUT_FAULT_INJECT=enospc:" + std::to_string(n));
    if (r.exit_code == 0) break;
    ++faults;
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_TRUE(contains(r.err, "No space left on device")) << r.err;
    EXPECT_TRUE(snapshot(out) == before) << "step " << n;
    EXPECT_EQ(around(out), (std::set<std::string>{".lut.lock", "lut"})) << "step " << n;
  }
  // Every step before the commit (6); after it the table is in place and a full disk is moot.
  EXPECT_GE(faults, 6);
}

// A real full filesystem: a 256 KiB tmpfs holding a small valid table; a bake that needs more
// than what is left fails with exit 2 and leaves the table valid and alone. Needs mount(2)
// (root with CAP_SYS_ADMIN); skipped elsewhere, where the injected ENOSPC above still runs.
TEST_F(CliBakeAtomic, BakeThatDoesNotFitASmallFilesystemLeavesItValid) {
  REQUIRE_OPENCL();
  const fs::path mnt = dir_ / "small_fs";
  fs::create_directories(mnt);
  if (::mount("tmpfs", mnt.c_str(), "tmpfs", 0, "size=256k") != 0)
    GTEST_SKIP() << "cannot mount a tmpfs here (not root or no CAP_SYS_ADMIN)";
  struct Unmount {
    fs::path p;
    ~Unmount() { ::umount(p.c_str()); }
  } unmount{mnt};
  const fs::path out = mnt / "lut";
  // The small bake: 14 KB + 82 KB of tables (measured), fits.
  ASSERT_EQ(bake(out, "--preset earth" + kSmall).exit_code, 0);
  const auto before = snapshot(out);
  // 8x64x8x16 scattering: 16 times the small one's texels, over 1 MB uncompressed.
  const CmdResult r = bake(out, "--preset earth --no-compression --size-scattering 8x64x8x16 --samples 16");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "No space left on device")) << r.err;
  EXPECT_TRUE(snapshot(out) == before);
  EXPECT_EQ(check(out).exit_code, 0);
  EXPECT_EQ(around(out), (std::set<std::string>{".lut.lock", "lut"}));
}

// The lock: while another process holds PARENT/.NAME.lock, a bake fails at once (exit 2)
// naming it and changes nothing; with --wait it waits, and completes once the lock is free.
TEST_F(CliBakeAtomic, ASecondBakeFailsNamingTheFirstOrWaitsWithWait) {
  REQUIRE_OPENCL();
  const fs::path out = dir_ / "lut";
  ASSERT_EQ(bake(out, "--preset earth" + kSmall).exit_code, 0);
  const auto before = snapshot(out);
  const fs::path lock_file = dir_ / ".lut.lock";
  const int fd = ::open(lock_file.c_str(), O_RDWR | O_CLOEXEC);
  ASSERT_GE(fd, 0) << "the bake left no lock file " << lock_file;
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
  const std::string pid = std::to_string(::getpid());
  ASSERT_EQ(::ftruncate(fd, 0), 0);
  ASSERT_EQ(::pwrite(fd, pid.data(), pid.size(), 0), static_cast<ssize_t>(pid.size()));

  const CmdResult refused = bake(out, "--preset seed" + kSmall);
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_TRUE(contains(refused.err, "another bake (PID " + pid + ")")) << refused.err;
  EXPECT_TRUE(contains(refused.err, "--wait")) << refused.err;
  EXPECT_TRUE(snapshot(out) == before);

  // --wait: the bake blocks in flock(2); /proc/locks shows a blocked request as a "->" line
  // for the lock file's inode. Release the lock once it is there (no sleep decides anything:
  // the 20 s bound only ends a broken run).
  CmdResult waited{};
  std::thread waiter([&] { waited = bake(out, "--wait --preset seed" + kSmall); });
  struct stat st {};
  ASSERT_EQ(::fstat(fd, &st), 0);
  const std::string inode = ":" + std::to_string(st.st_ino) + " ";
  bool blocked = false;
  for (int i = 0; i < 2000 && !blocked; ++i) {
    std::ifstream locks("/proc/locks");
    for (std::string line; std::getline(locks, line);)
      blocked = blocked || (contains(line, "->") && contains(line, inode));
    if (!blocked) ::usleep(10000);
  }
  EXPECT_TRUE(blocked) << "the --wait bake never waited on the lock";
  ::close(fd);
  waiter.join();
  EXPECT_EQ(waited.exit_code, 0) << waited.err;
  EXPECT_TRUE(snapshot(out) != before);
  EXPECT_EQ(check(out).exit_code, 0);
}

// Two bakes started together into one directory, three times: each exits 0 or fails with the
// lock's message, at least one succeeds, and the directory is always valid; with --wait both
// succeed.
TEST_F(CliBakeAtomic, TwoBakesAtOnceNeverLeaveTheDirectoryInvalid) {
  REQUIRE_OPENCL();
  const fs::path out = dir_ / "lut";
  const std::string exe = "'" + std::string(SKYLUT_EXE) + "' bake -q --out '" + out.string() + "'" + kSmall;
  for (const std::string wait : {"", " --wait"}) {
    for (int round = 0; round < 3; ++round) {
      const std::string a = (dir_ / "a").string(), b = (dir_ / "b").string();
      const CmdResult r = run_shell("(" + exe + wait + " --preset earth 2>'" + a + ".err'; echo $? >'" + a + "') & (" +
                                    exe + wait + " --preset seed 2>'" + b + ".err'; echo $? >'" + b + "') & wait");
      ASSERT_EQ(r.exit_code, 0);
      int successes = 0;
      for (const std::string& p : {a, b}) {
        const int code = std::stoi(slurp(p));
        const std::string err = slurp(p + ".err");
        EXPECT_TRUE(code == 0 || (wait.empty() && code == 2 && contains(err, "another bake"))) << code << ": " << err;
        successes += code == 0;
      }
      EXPECT_GE(successes, wait.empty() ? 1 : 2);
      const CmdResult c = check(out);
      EXPECT_EQ(c.exit_code, 0) << c.err;
    }
  }
}

// Sizes outside what a profile records ([1, 4096] per axis), 0 meaning the default, and
// tables too large for --max-bytes are refused before any work: exit 2 naming the option and
// value, nothing created, and the error comes before the (missing) device is looked for.
TEST_F(CliBakeAtomic, SizesAndMemoryAreRefusedBeforeAnyWork) {
  const fs::path out = dir_ / "never";
  struct Case {
    std::string args, needle;
  };
  const std::vector<Case> cases = {
      {"--size-transmittance 8192x16", "--size-transmittance = '8192x16': MU = 8192 is outside [1, 4096]"},
      {"--size-transmittance 4x4097", "R = 4097 is outside [1, 4096]"},
      {"--size-transmittance -4x2", "MU = -4 is outside [1, 4096]"},
      {"--size-transmittance 0x0", "MU = 0 is outside"},
      {"--size-transmittance 0x10", "MU = 0 is outside"},
      {"--size-scattering 2x8192x2x2", "--size-scattering = '2x8192x2x2': MU = 8192 is outside"},
      {"--tables transmittance --size-transmittance 16384x16384", "MU = 16384 is outside"},
      {"--max-bytes 1000", "--max-bytes allows 1000 bytes"},
      {"--max-bytes 0", "--max-bytes = '0' is not a byte count"},
      {"--max-bytes 12X", "--max-bytes = '12X'"},
      {"--max-bytes ''", "--max-bytes: an empty value"},
  };
  for (const Case& c : cases) {
    const CmdResult r = bake(out, "--preset earth" + kNoDevice + " " + c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << ": " << r.err;
    EXPECT_TRUE(contains(r.err, c.needle)) << c.args << ": " << r.err;
    EXPECT_FALSE(contains(r.err, "no-such-opencl-device")) << c.args << " reached the device: " << r.err;
    EXPECT_FALSE(fs::exists(out)) << c.args;
  }
}

// The memory estimate is what --max-bytes compares: the estimate the refusal prints passes as
// the limit, one byte less is refused.
TEST_F(CliBakeAtomic, MaxBytesIsComparedWithTheEstimate) {
  REQUIRE_OPENCL();
  const fs::path out = dir_ / "lut";
  const CmdResult refused = bake(out, "--preset earth --max-bytes 1" + kSmall);
  ASSERT_EQ(refused.exit_code, 2) << refused.err;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(refused.err, m, std::regex("needs about ([0-9]+) bytes"))) << refused.err;
  const unsigned long long estimate = std::stoull(m[1]);
  // 64x16 transmittance and 8x16x8x4 scattering: about 0.5 MiB of buffers over the process's
  // 96 MiB (bake_memory.cpp: measured 91.4 MiB peak RSS for this bake on PoCL).
  EXPECT_GT(estimate, 96ull << 20);
  EXPECT_LT(estimate, 100ull << 20);
  EXPECT_EQ(bake(out, "--preset earth --max-bytes " + std::to_string(estimate - 1) + kSmall).exit_code, 2);
  EXPECT_FALSE(fs::exists(out));
  const CmdResult ok = bake(out, "--preset earth --max-bytes " + std::to_string(estimate) + kSmall);
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
}

// An output directory that cannot be written is refused before the bake (the missing device
// is never reached): under /proc nothing can be created, even by root.
TEST_F(CliBakeAtomic, UnwritableOutputIsRefusedBeforeTheBake) {
  for (const std::string out : {"/proc/self/skylut_out", "/proc/skylut_no_such_dir/lut"}) {
    const CmdResult r = bake(out, "--preset earth" + kNoDevice + kSmall);
    EXPECT_EQ(r.exit_code, 2) << out << ": " << r.err;
    EXPECT_TRUE(contains(r.err, out.substr(out.rfind('/') + 1))) << out << ": " << r.err;
    EXPECT_FALSE(contains(r.err, "no-such-opencl-device")) << out << " reached the device: " << r.err;
  }
  if (::geteuid() != 0) {  // permissions do not stop root
    const fs::path ro = dir_ / "read_only";
    fs::create_directories(ro);
    fs::permissions(ro, fs::perms::owner_read | fs::perms::owner_exec);
    const CmdResult r = bake(ro / "lut", "--preset earth" + kNoDevice + kSmall);
    fs::permissions(ro, fs::perms::owner_all);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_FALSE(contains(r.err, "no-such-opencl-device")) << r.err;
  }
}

}  // namespace

namespace {

// Temporaries of dead writers (PID 99999999 exceeds Linux's pid_max, so it never runs) inside
// and next to DIR: `check` passes and names each; the next bake removes them; a live
// process's temporary (this test's PID) is left alone.
TEST_F(CliBakeAtomic, CheckReportsStaleTemporariesAndTheNextBakeRemovesThem) {
  REQUIRE_OPENCL();
  const fs::path out = dir_ / "lut";
  ASSERT_EQ(bake(out, "--preset earth" + kSmall).exit_code, 0);
  const fs::path inside = out / ".scattering_mie.exr.tmp-99999999-0";
  const fs::path beside = dir_ / ".lut.tmp-99999999-3";
  const fs::path live = dir_ / (".lut.tmp-" + std::to_string(::getpid()) + "-0");
  std::ofstream(inside) << "partial";
  fs::create_directories(beside);
  std::ofstream(beside / "transmittance.exr") << "partial";
  fs::create_directories(live);
  const CmdResult c = check(out);
  EXPECT_EQ(c.exit_code, 0) << c.err;
  EXPECT_TRUE(contains(c.out, inside.string() + ": stale temporary")) << c.out;
  EXPECT_TRUE(contains(c.out, beside.string() + ": stale temporary")) << c.out;
  EXPECT_FALSE(contains(c.out, live.filename().string())) << c.out;
  ASSERT_EQ(bake(out, "--preset earth" + kSmall).exit_code, 0);
  EXPECT_FALSE(fs::exists(inside));
  EXPECT_FALSE(fs::exists(beside));
  EXPECT_TRUE(fs::exists(live));
  EXPECT_FALSE(contains(check(out).out, "stale")) << check(out).out;
}

// A subdirectory inside DIR cannot be carried into the new directory: refused before the
// kernels (the missing device is never reached), DIR untouched.
TEST_F(CliBakeAtomic, SubdirectoryInTheOutputIsRefusedBeforeTheBake) {
  REQUIRE_OPENCL();
  const fs::path out = dir_ / "lut";
  ASSERT_EQ(bake(out, "--preset earth" + kSmall).exit_code, 0);
  fs::create_directories(out / "renders");
  const auto before = entries(out);
  const CmdResult r = bake(out, "--preset earth" + kNoDevice + kSmall);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "renders")) << r.err;
  EXPECT_FALSE(contains(r.err, "no-such-opencl-device")) << r.err;
  EXPECT_EQ(entries(out), before);
  EXPECT_EQ(around(out), (std::set<std::string>{".lut.lock", "lut"}));
}

}  // namespace

namespace {

// The commit on a filesystem without RENAME_EXCHANGE (forced by SKYLUT_FAULT_INJECT's
// no-exchange): a crash at each step leaves the old or the new directory, except between the
// fallback's two renames, where DIR is missing and its old copy aside; the next bake restores
// that copy before anything else (here it then fails on the missing device) and it checks valid.
TEST_F(CliBakeAtomic, CrashDuringTheFallbackCommitLeavesARestorableDirectory) {
  REQUIRE_OPENCL();
  const fs::path out = dir_ / "lut";
  ASSERT_EQ(bake(out, "--preset earth" + kSmall).exit_code, 0);
  const auto old_files = snapshot(out);
  bool restored = false;
  int faults = 0;
  for (int n = 1; n <= 40; ++n) {
    const CmdResult r = bake(out, "--preset seed" + kSmall, "SKYLUT_FAULT_INJECT=no-exchange,write:" + std::to_string(n));
    if (!fs::exists(out)) {
      EXPECT_TRUE(contains(r.err, "old directory renamed aside")) << "step " << n << ": " << r.err;
      EXPECT_NE(bake(out, "--preset seed" + kNoDevice + kSmall).exit_code, 0);
      ASSERT_TRUE(fs::exists(out)) << "the next bake did not restore the old directory";
      EXPECT_TRUE(snapshot(out) == old_files);
      restored = true;
    }
    const CmdResult c = check(out);
    ASSERT_EQ(c.exit_code, 0) << "after a crash at write step " << n << ": " << c.err;
    if (r.exit_code == 0) break;
    ++faults;
  }
  EXPECT_TRUE(restored) << "no step fell between the fallback's renames";
  EXPECT_GE(faults, 8);
  EXPECT_EQ(check(out).exit_code, 0);
}

}  // namespace
