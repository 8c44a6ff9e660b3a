// Files replaced atomically, for every writer of the product (tables, manifests, images, the
// viewer's saves): the content goes to a temporary DIR/.NAME.tmp-PID-N in the destination's
// directory, is fsynced, and is renamed onto DIR/NAME (rename(2) replaces atomically within one
// filesystem), so a reader sees the old file or the new one, never a part, and a failed or
// interrupted write leaves the old file as it was.
#pragma once

#include <filesystem>
#include <functional>
#include <string>

namespace skylut::lut_formats {

// DIR/.NAME.tmp-PID-N for DIR/NAME: unique within the process (a counter) and across
// processes (the PID).
std::filesystem::path temporary_path_for(const std::filesystem::path& destination);

// fsync(2) of a written file through a fresh descriptor (OpenEXR and iostreams do not expose
// theirs); throws std::system_error.
void fsync_file(const std::filesystem::path& path);
// fsync(2) of a directory after a rename into it, best effort (some filesystems refuse it):
// never throws.
void fsync_directory(const std::filesystem::path& directory) noexcept;

// Writes `destination` atomically: `write_temporary` writes the whole content to the path it is
// given (temporary_path_for(destination)), which is then fsynced and renamed onto the
// destination. On any failure the temporary is removed, the destination left as it was, and a
// LutError naming the destination is thrown.
void atomic_write(const std::filesystem::path& destination,
                  const std::function<void(const std::filesystem::path&)>& write_temporary);
// The same for a text.
void atomic_write_text(const std::filesystem::path& destination, const std::string& text);

}  // namespace skylut::lut_formats
