#pragma once
// Shared helpers of the recorder unit tests: a scratch directory and synthetic messages.

#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <random>
#include <string>

#include "swarm/recorder/storage.hpp"

namespace swarm::recorder::test {

/// A fresh directory under the system temp dir, removed at destruction.
class ScratchDir {
  public:
    explicit ScratchDir(const std::string& tag) {
        path_ = std::filesystem::temp_directory_path() /
                ("swarm_rec_" + tag + "_" + std::to_string(::getpid()) + "_" +
                 std::to_string(counter()++));
        std::filesystem::remove_all(path_);
        std::filesystem::create_directories(path_);
    }
    ~ScratchDir() {
        std::error_code ec;
        std::filesystem::remove_all(path_, ec);
    }
    [[nodiscard]] std::string file(const std::string& name) const {
        return (path_ / name).string();
    }

  private:
    static int& counter() {
        static int c = 0;
        return c;
    }
    std::filesystem::path path_;
};

inline WriterGuid make_guid(std::uint8_t id) {
    WriterGuid g{};
    for (std::size_t i = 0; i < g.size(); ++i) g[i] = static_cast<std::uint8_t>(i * 7 + id);
    g[15] = id;
    return g;
}

inline SerializedMessage make_message(const std::string& topic, std::uint8_t writer,
                                      std::uint64_t seq, std::int64_t reception_ns,
                                      std::size_t payload_bytes = 64) {
    SerializedMessage m;
    m.topic = topic;
    m.type = "swarm::" + topic;
    m.writer_guid = make_guid(writer);
    m.writer_seq = seq;
    m.source_timestamp_ns = reception_ns - 1000 - static_cast<std::int64_t>(seq % 7);
    m.reception_timestamp_ns = reception_ns;
    m.payload.resize(payload_bytes);
    for (std::size_t i = 0; i < payload_bytes; ++i) {
        m.payload[i] = static_cast<std::uint8_t>((seq * 31 + i * 17 + writer) & 0xff);
    }
    return m;
}

}  // namespace swarm::recorder::test
