// write_file_atomic checks every write (probe finding 7: counters.json became 0-byte files on a
// full disk while the agents exited 0), and read_config_file bounds what it reads (finding 8:
// the loaders read /dev/zero until they hung or ran out of memory).
#include "swarm/common/file.hpp"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "swarm/common/error.hpp"

namespace swarm {
namespace {

namespace fs = std::filesystem;

fs::path temp_dir(const std::string& name) {
    const fs::path d =
        fs::temp_directory_path() / ("swarm_common_" + name + "_" + std::to_string(::getpid()));
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

/// A file size limit stands in for a full disk: write() fails (EFBIG) past `bytes`.
class FileSizeLimit {
  public:
    explicit FileSizeLimit(rlim_t bytes) {
        ::getrlimit(RLIMIT_FSIZE, &old_);
        old_handler_ = std::signal(SIGXFSZ, SIG_IGN);
        rlimit r = old_;
        r.rlim_cur = bytes;
        ::setrlimit(RLIMIT_FSIZE, &r);
    }
    ~FileSizeLimit() {
        ::setrlimit(RLIMIT_FSIZE, &old_);
        std::signal(SIGXFSZ, old_handler_);
    }
    FileSizeLimit(const FileSizeLimit&) = delete;
    FileSizeLimit& operator=(const FileSizeLimit&) = delete;

  private:
    rlimit old_{};
    void (*old_handler_)(int) = SIG_DFL;
};

TEST(WriteFileAtomic, WritesAndReplaces) {
    const auto dir = temp_dir("write");
    const std::string f = (dir / "a.json").string();
    ASSERT_TRUE(write_file_atomic(f, "one\n"));
    ASSERT_TRUE(write_file_atomic(f, "two\n"));
    EXPECT_EQ(slurp(f), "two\n");
    EXPECT_FALSE(fs::exists(f + ".tmp"));
}

TEST(WriteFileAtomic, AFailedWriteIsReportedAndKeepsTheOldContent) {
    const auto dir = temp_dir("full");
    const std::string f = (dir / "counters.json").string();
    ASSERT_TRUE(write_file_atomic(f, "old\n"));
    const std::string big(64 * 1024, 'x');
    std::string error;
    {
        FileSizeLimit full(1024);
        EXPECT_FALSE(write_file_atomic(f, big, &error));
    }
    EXPECT_NE(error.find("write"), std::string::npos) << error;
    EXPECT_EQ(slurp(f), "old\n");  // not a 0-byte or a truncated file
    EXPECT_FALSE(fs::exists(f + ".tmp"));
}

TEST(WriteFileAtomic, AnUnwritableTargetIsReported) {
    const auto dir = temp_dir("dir");
    const std::string f = (dir / "x.json").string();
    fs::create_directories(f + ".tmp");  // the temporary cannot be created
    std::string error;
    EXPECT_FALSE(write_file_atomic(f, "x", &error));
    EXPECT_NE(error.find("cannot create"), std::string::npos) << error;
    EXPECT_FALSE(fs::exists(f));
}

TEST(ReadConfigFile, ReadsARegularFile) {
    const auto dir = temp_dir("read");
    const auto f = dir / "s.yaml";
    std::ofstream(f) << "a: 1\n";
    EXPECT_EQ(read_config_file(f, "scenario file"), "a: 1\n");
}

TEST(ReadConfigFile, RefusesDevicesDirectoriesAndHugeFiles) {
    const auto dir = temp_dir("refuse");
    try {
        (void)read_config_file("/dev/zero", "scenario file");
        FAIL() << "/dev/zero was read";
    } catch (const ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("/dev/zero: scenario file is not a regular file"),
                  std::string::npos)
            << e.what();
    }
    EXPECT_THROW((void)read_config_file(dir, "scenario file"), ConfigError);
    EXPECT_THROW((void)read_config_file(dir / "missing.yaml", "scenario file"), ConfigError);
    const auto big = dir / "big.yaml";
    {
        std::ofstream out(big);
        out << std::string(2048, '#');
    }
    try {
        (void)read_config_file(big, "airframe file", 1024);
        FAIL() << "a file over the limit was read";
    } catch (const ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("more than the limit of 1024"), std::string::npos)
            << e.what();
    }
    if (fs::exists("/dev/null")) {
        EXPECT_THROW((void)read_config_file("/dev/null", "sweep file"), ConfigError);
    }
}

}  // namespace
}  // namespace swarm
