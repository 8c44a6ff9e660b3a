// Reading a small text input (an atmosphere, a profile, a manifest) whole, safely: only a
// regular file (a FIFO or a device such as /dev/zero would block or never end), its size
// checked before a byte is read, no NUL byte (nlohmann's parser stops at the first one and
// would accept "{...}\0junk"). Every failure is a TextFileError whose message names the file.
#pragma once

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace skylut::atmosphere {

// Largest JSON input: an atmosphere file is about 1 KiB, a profile 0.5 KiB, a manifest 4 KiB
// plus the atmosphere it embeds; 1 MiB leaves room for long descriptions (kMaxTextFieldBytes)
// and bounds what a wrong path (a log, a table) makes the parser hold.
inline constexpr std::uintmax_t kMaxJsonFileBytes = std::uintmax_t{1} << 20;

// Largest `name` or `description` string: both are copied into every EXR header and the
// manifest, so their size is paid once per table written; 64 KiB is a page of prose.
inline constexpr std::size_t kMaxTextFieldBytes = std::size_t{64} << 10;

class TextFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "SOURCE:LINE:COLUMN: a NUL byte ..." for the first NUL in `text`, or "" when there is none.
// Line and column are 1-based; the column counts bytes.
inline std::string nul_byte_message(std::string_view text, std::string_view source) {
  const std::size_t at = text.find('\0');
  if (at == std::string_view::npos) return {};
  std::size_t line = 1, line_start = 0;
  for (std::size_t i = 0; i < at; ++i)
    if (text[i] == '\n') ++line, line_start = i + 1;
  return std::string(source) + ":" + std::to_string(line) + ":" + std::to_string(at - line_start + 1) +
         ": a NUL byte; a text file holds none (is this a binary file?)";
}

// The content of `path`, `what` naming it in messages ("atmosphere file", "profile file"):
//   "PATH: cannot open the WHAT: REASON" / "PATH: the WHAT is not a regular file (a FIFO)" /
//   "PATH: the WHAT is 5000000 bytes; at most 1048576 are read" / the NUL message above.
inline std::string read_text_file(const std::filesystem::path& path, std::string_view what,
                                  std::uintmax_t max_bytes = kMaxJsonFileBytes) {
  const std::string source = path.string();
  auto fail = [&](const std::string& message) -> void { throw TextFileError(source + ": " + message); };
  auto fail_errno = [&](const std::string& doing, int error) {
    fail(doing + " the " + std::string(what) + ": " + std::generic_category().message(error));
  };
  // Opened with O_NONBLOCK, then checked through the descriptor: an ordinary open of a FIFO
  // without a writer blocks, and a path checked before opening may be swapped after. The flag
  // has no effect on the regular file that is then read.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) fail_errno("cannot open", errno);
  const std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(::fdopen(fd, "rb"), &std::fclose);
  if (!file) {
    const int error = errno;
    ::close(fd);
    fail_errno("cannot open", error);
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0) fail_errno("cannot read", errno);
  if (S_ISDIR(st.st_mode)) fail_errno("cannot read", EISDIR);  // "...: Is a directory"
  if (!S_ISREG(st.st_mode)) {
    const char* kind = S_ISFIFO(st.st_mode) ? "a FIFO" : S_ISCHR(st.st_mode) ? "a character device"
                       : S_ISBLK(st.st_mode) ? "a block device" : S_ISSOCK(st.st_mode) ? "a socket" : "not a file";
    fail("the " + std::string(what) + " is " + kind + ", not a regular file");
  }
  const auto too_big = [&](std::uintmax_t bytes) {
    fail("the " + std::string(what) + " is " + std::to_string(bytes) + " bytes; at most " +
         std::to_string(max_bytes) + " are read");
  };
  if (static_cast<std::uintmax_t>(st.st_size) > max_bytes) too_big(static_cast<std::uintmax_t>(st.st_size));
  std::string text;
  char buffer[4096];
  std::size_t count;
  while ((count = std::fread(buffer, 1, sizeof buffer, file.get())) > 0) {
    text.append(buffer, count);
    if (text.size() > max_bytes) too_big(text.size());  // grew while being read
  }
  if (std::ferror(file.get())) fail_errno("cannot read", errno);
  if (const std::string nul = nul_byte_message(text, source); !nul.empty()) throw TextFileError(nul);
  return text;
}

}  // namespace skylut::atmosphere
