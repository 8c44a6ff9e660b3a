// Atomic file replacement (skylut/lut_formats/atomic_file.hpp): write DIR/.NAME.tmp-PID-N,
// fsync it, rename() it onto DIR/NAME, fsync DIR.
#include "skylut/lut_formats/atomic_file.hpp"

#include <atomic>
#include <cerrno>
#include <fstream>
#include <string>
#include <system_error>

#include <fcntl.h>
#include <unistd.h>

#include "lut_internal.hpp"

namespace skylut::lut_formats {
namespace {

std::atomic<unsigned long> g_temp_counter{0};

void fsync_path(const std::filesystem::path& path, bool directory) {
  const int fd = ::open(path.c_str(), (directory ? O_RDONLY | O_DIRECTORY : O_RDONLY) | O_CLOEXEC);
  if (fd < 0) throw std::system_error(errno, std::generic_category(), "open for fsync");
  const int rc = ::fsync(fd);
  const int saved = errno;
  ::close(fd);
  if (rc != 0) throw std::system_error(saved, std::generic_category(), "fsync");
}

}  // namespace

std::filesystem::path temporary_path_for(const std::filesystem::path& destination) {
  // Built by appending: GCC 12 reports a false -Wrestrict for "." + std::string.
  std::string name = ".";
  name += destination.filename().string();
  name += ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(g_temp_counter.fetch_add(1));
  return destination.parent_path() / name;
}

void fsync_file(const std::filesystem::path& path) { fsync_path(path, false); }

void fsync_directory(const std::filesystem::path& directory) noexcept {
  try {
    fsync_path(directory.empty() ? std::filesystem::path(".") : directory, true);
  } catch (const std::exception&) {
  }
}

void atomic_write(const std::filesystem::path& destination,
                  const std::function<void(const std::filesystem::path&)>& write_temporary) {
  namespace fs = std::filesystem;
  using detail::fail;
  const fs::path name = destination.filename();
  if (name.empty() || name == "." || name == "..")
    fail(destination, "not a file path; expected DIR/NAME");
  const fs::path temporary = temporary_path_for(destination);
  const auto remove_temporary = [&] {
    std::error_code ignored;
    fs::remove(temporary, ignored);
  };
  try {
    write_temporary(temporary);
    fsync_file(temporary);
    fs::rename(temporary, destination);
  } catch (const LutError&) {
    remove_temporary();
    throw;
  } catch (const std::exception& e) {
    remove_temporary();
    fail(destination, std::string("cannot write (through temporary ") +
                          temporary.filename().string() + "): " + e.what());
  } catch (...) {
    remove_temporary();
    fail(destination, "cannot write: unknown error");
  }
  // The rename is done; making it durable is best effort, and a failure here must not report
  // the completed write as failed.
  fsync_directory(destination.parent_path());
}

void atomic_write_text(const std::filesystem::path& destination, const std::string& text) {
  atomic_write(destination, [&](const std::filesystem::path& temporary) {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out << text;
    out.close();
    if (!out) throw std::runtime_error("cannot write " + temporary.string());
  });
}

}  // namespace skylut::lut_formats
