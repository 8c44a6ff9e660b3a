// Running the skylut executable from tests as a user would: a shell command, its exit code,
// stdout and stderr, in a fresh temporary directory per test.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

namespace skylut::test {
namespace fs = std::filesystem;

struct CmdResult {
  int exit_code;
  std::string out, err;
};

inline bool contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

inline std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs `command` in a shell, no stdin; stdout and stderr go to the given files.
inline int shell(const std::string& command, const fs::path& out, const fs::path& err) {
  const std::string cmd = command + " >'" + out.string() + "' 2>'" + err.string() + "' </dev/null";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Small earth tables: every option of a bake is exercised, a bake takes well under a second
// (its verification too: 100 geometries instead of the default 2,000; a later --verify wins).
inline const std::string kSmallBake =
    " --size-transmittance 64x16 --size-scattering 8x16x8x4 --samples 16 --transmittance-samples 32 --verify 100";

// Whether `skylut devices` finds an OpenCL device (asked once per process).
inline bool opencl_available() {
  static const bool available = [] {
    const std::string cmd = std::string("'") + SKYLUT_EXE + "' devices >/dev/null 2>&1 </dev/null";
    const int status = std::system(cmd.c_str());
    return WIFEXITED(status) && WEXITSTATUS(status) == 0;
  }();
  return available;
}

// Skips the test, with the reason, where no OpenCL device can bake tables.
#define REQUIRE_OPENCL()                                                                   \
  do {                                                                                     \
    if (!::skylut::test::opencl_available())                                               \
      GTEST_SKIP() << "no OpenCL device: `skylut devices` exits non-zero (install PoCL or " \
                      "an OpenCL driver)";                                                 \
  } while (0)

// The names in a directory.
inline std::set<std::string> entries(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
  return names;
}

// Every file of a directory, name -> bytes.
inline std::vector<std::pair<std::string, std::string>> snapshot(const fs::path& dir) {
  std::vector<std::pair<std::string, std::string>> files;
  for (const auto& name : entries(dir)) files.emplace_back(name, slurp(dir / name));
  return files;
}

// Base fixture: dir_ is a fresh directory named after the test, removed afterwards.
class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("skylut_" + std::string(info->test_suite_name()) + "_" +
                                        info->name() + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // `skylut ARGS`
  CmdResult run(const std::string& args) { return run_shell(std::string("'") + SKYLUT_EXE + "' " + args); }
  CmdResult run_shell(const std::string& command) {
    const fs::path out = dir_ / "stdout", err = dir_ / "stderr";
    const int rc = shell(command, out, err);
    return {rc, slurp(out), slurp(err)};
  }
  fs::path write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }
  fs::path dir_;
};

}  // namespace skylut::test
