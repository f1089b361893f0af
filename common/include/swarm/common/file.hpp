#pragma once
// Writing a file so that a reader sees either the old or the whole new content, never a part.

#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <system_error>

namespace swarm {

/// Writes `text` to `path` + ".tmp" and renames it over `path` (atomic on one file system).
/// Returns false (never throws but std::bad_alloc) if the file cannot be written or renamed.
[[nodiscard]] inline bool write_file_atomic(const std::string& path, std::string_view text) {
    const std::string tmp = path + ".tmp";
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        if (!out) return false;
        out.write(text.data(), static_cast<std::streamsize>(text.size()));
        out.close();
        if (!out) return false;
    }
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    return !ec;
}

}  // namespace swarm
