// Atomic file replacement (skylut/lut_formats/atomic_file.hpp): write DIR/.NAME.tmp-PID-N,
// fsync it, rename() it onto DIR/NAME, fsync DIR.
#include "skylut/lut_formats/atomic_file.hpp"

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>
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
                  const std::function<void(const std::filesystem::path&)>& write_temporary,
                  DirectorySync directory_sync) {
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
  if (directory_sync == DirectorySync::after_rename) fsync_directory(destination.parent_path());
}

void atomic_write_text(const std::filesystem::path& destination, const std::string& text) {
  atomic_write(destination, [&](const std::filesystem::path& temporary) {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out << text;
    out.close();
    if (!out) throw std::runtime_error("cannot write " + temporary.string());
  });
}

void atomic_write_bytes(const std::filesystem::path& destination, const char* data,
                        std::size_t size, DirectorySync directory_sync) {
  atomic_write(
      destination,
      [&](const std::filesystem::path& temporary) {
        const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
        if (fd < 0) throw std::system_error(errno, std::generic_category(), "cannot create");
        std::size_t done = 0;
        while (done < size) {
          const ::ssize_t n = ::write(fd, data + done, size - done);
          if (n < 0 && errno == EINTR) continue;
          if (n <= 0) {
            const int saved = n < 0 ? errno : EIO;
            ::close(fd);
            throw std::system_error(saved, std::generic_category(), "write");
          }
          done += static_cast<std::size_t>(n);
        }
        if (::close(fd) != 0) throw std::system_error(errno, std::generic_category(), "close");
      },
      directory_sync);
}

long temporary_owner_pid(const std::string& filename, const std::string& base) {
  // "." NAME (".tmp-" | ".old-") PID "-" N, PID and N decimal.
  if (filename.size() < 2 || filename[0] != '.') return 0;
  for (const char* marker : {".tmp-", ".old-"}) {
    const std::size_t at = filename.rfind(marker);
    if (at == std::string::npos || at < 2) continue;
    if (!base.empty() && filename.compare(1, at - 1, base) != 0) continue;
    if (!base.empty() && at - 1 != base.size()) continue;
    const std::string rest = filename.substr(at + 5);
    const std::size_t dash = rest.find('-');
    if (dash == std::string::npos || dash == 0 || dash + 1 == rest.size()) continue;
    bool digits = true;
    for (std::size_t i = 0; i < rest.size(); ++i)
      digits = digits && (i == dash || (rest[i] >= '0' && rest[i] <= '9'));
    if (!digits || dash > 9) continue;
    return std::strtol(rest.substr(0, dash).c_str(), nullptr, 10);
  }
  return 0;
}

namespace {
// kill(pid, 0) succeeds, or fails with EPERM, for a process that exists.
bool process_alive(long pid) {
  return pid > 0 && (::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM);
}
}  // namespace

std::vector<std::filesystem::path> stale_temporaries(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  std::vector<fs::path> out;
  fs::path target = dir.lexically_normal();
  if (target.filename().empty()) target = target.parent_path();
  std::error_code ec;
  if (fs::is_directory(target, ec))
    for (fs::directory_iterator it(target, ec), end; !ec && it != end; it.increment(ec)) {
      const long pid = temporary_owner_pid(it->path().filename().string());
      if (pid > 0 && !process_alive(pid)) out.push_back(it->path());
    }
  const std::string base = target.filename().string();
  const fs::path parent = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  if (!base.empty() && base != "." && base != "..")
    for (fs::directory_iterator it(parent, ec), end; !ec && it != end; it.increment(ec)) {
      const long pid = temporary_owner_pid(it->path().filename().string(), base);
      if (pid > 0 && !process_alive(pid)) out.push_back(target.parent_path() / it->path().filename());
    }
  return out;
}

}  // namespace skylut::lut_formats
