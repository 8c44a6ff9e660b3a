// BakeLock (bake_target.hpp): one bake at a time per output directory, by flock(2) on a lock
// file next to it (advisory: it orders skylut's own bakes, not other programs).
#include <cerrno>
#include <cstring>
#include <string>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include "bake_target.hpp"
#include "skylut/lut_formats/lut_file.hpp"

namespace skylut::generator::detail {
namespace fs = std::filesystem;

namespace {
fs::path lock_path_for(const fs::path& target) {
  std::string name = ".";
  name += target.filename().string();
  name += ".lock";
  return target.parent_path() / name;
}

// The PID the holder wrote into the lock file ("" while it has not written it yet).
std::string holder_of(int fd) {
  char buffer[32] = {};
  const ssize_t n = ::pread(fd, buffer, sizeof buffer - 1, 0);
  std::string s = n > 0 ? std::string(buffer, static_cast<std::size_t>(n)) : "";
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}
}  // namespace

BakeLock::BakeLock(const fs::path& target, bool wait) {
  const fs::path path = lock_path_for(target);
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw lut_formats::LutError(path.string() + ": cannot open the bake lock: " + std::strerror(errno) +
                                " (is the output's parent directory writable?)");
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int e = errno;
    if (e != EWOULDBLOCK || !wait) {
      const std::string holder = holder_of(fd_);
      ::close(fd_);
      fd_ = -1;
      if (e != EWOULDBLOCK)
        throw lut_formats::LutError(path.string() + ": cannot lock: " + std::strerror(e));
      throw lut_formats::LutError(target.string() + ": another bake" +
                                  (holder.empty() ? std::string() : " (PID " + holder + ")") +
                                  " is writing this directory (lock " + path.string() +
                                  "); wait for it to finish or pass --wait");
    }
    while (::flock(fd_, LOCK_EX) != 0) {
      if (errno == EINTR) continue;
      const int e2 = errno;
      ::close(fd_);
      fd_ = -1;
      throw lut_formats::LutError(path.string() + ": cannot lock: " + std::strerror(e2));
    }
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd_, 0) == 0) {
    const ssize_t written = ::pwrite(fd_, pid.data(), pid.size(), 0);
    (void)written;  // the PID only improves the other bake's message
  }
}

BakeLock::~BakeLock() {
  if (fd_ >= 0) ::close(fd_);  // closing the last descriptor releases the flock
}

}  // namespace skylut::generator::detail
