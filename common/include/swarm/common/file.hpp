#pragma once
// Files in and out: writing so that a reader sees either the old or the whole new content (and a
// failed write is reported, not left as an empty file), and reading a configuration file with a
// size bound (a file from outside is bounded where it enters).

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <string_view>

#include "swarm/common/error.hpp"

namespace swarm {

/// Writes `text` to `path` + ".tmp", fsyncs it and renames it over `path` (atomic on one file
/// system). Every write, fsync, close and the rename is checked: on any failure the temporary
/// file is removed, `path` keeps its old content, `error` (if given) says what failed and the
/// result is false. Never throws but std::bad_alloc.
[[nodiscard]] inline bool write_file_atomic(const std::string& path, std::string_view text,
                                            std::string* error = nullptr) {
    const std::string tmp = path + ".tmp";
    const auto failed = [&](const char* what, int err) {
        if (error) *error = tmp + ": " + what + ": " + std::strerror(err);
        ::unlink(tmp.c_str());
        return false;
    };
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) {
        if (error) *error = tmp + ": cannot create: " + std::strerror(errno);
        return false;
    }
    std::size_t done = 0;
    while (done < text.size()) {
        const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) {
            const int err = n < 0 ? errno : ENOSPC;
            ::close(fd);
            return failed("write", err);
        }
        done += static_cast<std::size_t>(n);
    }
    if (::fsync(fd) != 0) {
        const int err = errno;
        ::close(fd);
        return failed("fsync", err);
    }
    if (::close(fd) != 0) return failed("close", errno);
    if (::rename(tmp.c_str(), path.c_str()) != 0) return failed("rename", errno);
    return true;
}

/// Largest configuration file (scenario, sweep, airframe) read [bytes]: the largest real one
/// is a few kB.
inline constexpr std::uintmax_t kMaxConfigFileBytes = 4u << 20;

/// Reads a configuration file whole. Throws ConfigError naming the file if it is not a regular
/// file (a directory, /dev/zero, a FIFO), is larger than `max_bytes`, or cannot be read.
/// `what` names the kind of file in the message ("scenario file").
[[nodiscard]] inline std::string read_config_file(const std::filesystem::path& file,
                                                  const std::string& what,
                                                  std::uintmax_t max_bytes = kMaxConfigFileBytes) {
    const std::string name = file.string();
    const int fd = ::open(name.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
    if (fd < 0) throw ConfigError(name + ": cannot open " + what + ": " + std::strerror(errno));
    struct stat st {};
    if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        ::close(fd);
        throw ConfigError(name + ": " + what + " is not a regular file");
    }
    if (static_cast<std::uintmax_t>(st.st_size) > max_bytes) {
        ::close(fd);
        throw ConfigError(name + ": " + what + " is " + std::to_string(st.st_size) +
                          " bytes, more than the limit of " + std::to_string(max_bytes));
    }
    std::string text;
    char buf[65536];
    while (true) {
        const ssize_t n = ::read(fd, buf, sizeof buf);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) {
            const int err = errno;
            ::close(fd);
            throw ConfigError(name + ": cannot read " + what + ": " + std::strerror(err));
        }
        if (n == 0) break;
        text.append(buf, static_cast<std::size_t>(n));
        if (text.size() > max_bytes) {  // it grew while being read
            ::close(fd);
            throw ConfigError(name + ": " + what + " is more than the limit of " +
                              std::to_string(max_bytes) + " bytes");
        }
    }
    ::close(fd);
    return text;
}

}  // namespace swarm
