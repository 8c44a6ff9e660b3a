// Files replaced atomically, for every writer of the product (tables, manifests, images, the
// viewer's saves): the content goes to a temporary DIR/.NAME.tmp-PID-N in the destination's
// directory, is fsynced, and is renamed onto DIR/NAME (rename(2) replaces atomically within one
// filesystem), so a reader sees the old file or the new one, never a part, and a failed or
// interrupted write leaves the old file as it was.
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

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

// Whether an atomic write fsyncs the destination's directory after its rename. A writer that
// fills a fresh directory and fsyncs it once before committing it (a bake) skips the per-file
// directory fsync: the one before the commit makes every rename in it durable.
enum class DirectorySync { after_rename, by_caller };

// Writes `destination` atomically: `write_temporary` writes the whole content to the path it is
// given (temporary_path_for(destination)), which is then fsynced and renamed onto the
// destination. On any failure the temporary is removed, the destination left as it was, and a
// LutError naming the destination is thrown.
void atomic_write(const std::filesystem::path& destination,
                  const std::function<void(const std::filesystem::path&)>& write_temporary,
                  DirectorySync directory_sync = DirectorySync::after_rename);
// The same for a text.
void atomic_write_text(const std::filesystem::path& destination, const std::string& text);
// The same for bytes already in memory (one write(2) loop).
void atomic_write_bytes(const std::filesystem::path& destination, const char* data,
                        std::size_t size,
                        DirectorySync directory_sync = DirectorySync::after_rename);

// The PID in a temporary's name: .NAME.tmp-PID-N (a file being written, or a bake's fresh
// directory next to its target) or .NAME.old-PID-N (a directory being replaced); 0 for any
// other name. `base`, when not empty, is the NAME the temporary must be for.
long temporary_owner_pid(const std::string& filename, const std::string& base = "");

// Temporaries whose writer is no longer running (no process has the PID in the name): the
// .FILE.tmp-PID-N files inside DIR and the PARENT/.NAME.tmp-PID-N / .NAME.old-PID-N
// directories a bake of DIR left next to it. `skylut check` reports them, the next bake of DIR
// removes them; none makes the directory's tables invalid.
std::vector<std::filesystem::path> stale_temporaries(const std::filesystem::path& dir);

}  // namespace skylut::lut_formats
