// Atomic file replacement: write DIR/.NAME.tmp-PID-N, fsync it, rename() it onto DIR/NAME.
#include <atomic>
#include <cerrno>
#include <cstring>
#include <string>
#include <system_error>

#include <fcntl.h>
#include <unistd.h>

#include "lut_internal.hpp"

namespace skylut::lut_formats::detail {
namespace {

std::atomic<unsigned long> g_temp_counter{0};

// fsync through a fresh descriptor: OpenEXR and iostreams do not expose theirs. Throws
// std::system_error so that atomic_write reports it like any other write failure.
void fsync_path(const std::filesystem::path& path, bool directory) {
  const int fd = ::open(path.c_str(), (directory ? O_RDONLY | O_DIRECTORY : O_RDONLY) | O_CLOEXEC);
  if (fd < 0) throw std::system_error(errno, std::generic_category(), "open for fsync");
  const int rc = ::fsync(fd);
  const int saved = errno;
  ::close(fd);
  if (rc != 0) throw std::system_error(saved, std::generic_category(), "fsync");
}

}  // namespace

void atomic_write(const std::filesystem::path& destination,
                  const std::function<void(const std::filesystem::path&)>& write_temporary) {
  namespace fs = std::filesystem;
  const fs::path name = destination.filename();
  if (name.empty() || name == "." || name == "..")
    fail(destination, "not a file path; expected DIR/NAME");
  const fs::path dir = destination.parent_path();
  const fs::path temporary =
      dir / (std::string(".") + name.string() + ".tmp-" + std::to_string(::getpid()) + "-" +
             std::to_string(g_temp_counter.fetch_add(1)));
  const auto remove_temporary = [&] {
    std::error_code ignored;
    fs::remove(temporary, ignored);
  };
  try {
    write_temporary(temporary);
    fsync_path(temporary, false);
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
  // The rename is done; making it durable is best effort (some filesystems refuse a directory
  // fsync), and a failure here must not report the completed write as failed.
  try {
    fsync_path(dir.empty() ? fs::path(".") : dir, true);
  } catch (const std::exception&) {
  }
}

}  // namespace skylut::lut_formats::detail
