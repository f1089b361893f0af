#pragma once
// A Foxglove WebSocket protocol server (subprotocol "foxglove.websocket.v1",
// https://github.com/foxglove/ws-protocol/blob/main/docs/spec.md) over our RFC 6455 code
// (websocket.hpp) and POSIX sockets. Server -> client: serverInfo, advertise (every channel, on
// connect), status, and binary messageData frames (opcode 1, uint32 subscription id, uint64 log
// time [ns], payload; little endian). Client -> server: subscribe, unsubscribe. No capability is
// advertised, so clients may send nothing else.
//
// Bounded memory: each client has an output buffer of at most client_buffer_bytes; a message
// that does not fit is dropped for that client (counted), never queued. Bad client input (a bad
// handshake, an oversized or malformed frame, an unknown op, bad JSON) closes that client with a
// logged reason. No DDS, no printing (events go to ServerOptions::log).

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

namespace swarm::recorder::foxglove {

inline constexpr const char* kSubprotocol = "foxglove.websocket.v1";

struct Channel {
    std::uint32_t id = 0;
    std::string topic;
    std::string encoding;  ///< message encoding, e.g. "json"
    std::string schema_name;
    std::string schema;
    std::string schema_encoding;  ///< e.g. "jsonschema"
};

// ---- the protocol's JSON messages (pure) ----------------------------------------------------
struct Subscribe {
    std::vector<std::pair<std::uint32_t, std::uint32_t>> subscriptions;  ///< (id, channelId)
};
struct Unsubscribe {
    std::vector<std::uint32_t> subscription_ids;
};
/// An op of the spec that needs a capability this server does not advertise (answered with a
/// warning status, the connection stays).
struct Unsupported {
    std::string op;
};
/// Input to close the connection for: not JSON, not an object, no string "op", an op the spec
/// does not know, or a known op with missing / mistyped fields.
struct BadMessage {
    std::uint16_t close_code = 0;  ///< RFC 6455 status: 1007 (bad JSON), 1008 (bad message)
    std::string reason;
};
using ClientMessage = std::variant<Subscribe, Unsubscribe, Unsupported, BadMessage>;

/// Parses one text message from a client. Bounded: at most 1024 entries per (un)subscribe.
[[nodiscard]] ClientMessage parse_client_message(std::string_view text);

[[nodiscard]] std::string server_info_json(const std::string& name, const std::string& session);
[[nodiscard]] std::string advertise_json(const std::vector<Channel>& channels);
/// level: 0 info, 1 warning, 2 error.
[[nodiscard]] std::string status_json(int level, std::string_view message);
/// The payload of a binary messageData frame: opcode 0x01, subscription id, log time, data.
void message_data(std::vector<std::uint8_t>& out, std::uint32_t subscription_id,
                  std::uint64_t log_time_ns, std::string_view data);

// ---- the server -------------------------------------------------------------------------------
struct ServerOptions {
    std::string host = "127.0.0.1";  ///< IPv4 address to listen on
    std::uint16_t port = 8765;       ///< 0 = any free port (see Server::port())
    std::string name = "swarmfield";
    std::size_t max_clients = 16;                ///< more are refused with HTTP 503
    std::size_t client_buffer_bytes = 4u << 20;  ///< output buffer per client [B]
    std::size_t max_client_message = 64u << 10;  ///< largest client frame / message [B]
    /// A client that has not completed the opening handshake by then is refused (HTTP 408) [ms].
    int handshake_timeout_ms = 5000;
    /// Event log: level 0 info, 1 warning; one line per event (connect, close and why, drops).
    std::function<void(int level, const std::string& line)> log;
};

struct ServerStats {
    std::uint64_t published = 0;       ///< publish() calls
    std::uint64_t frames_queued = 0;   ///< messageData frames queued to clients
    std::uint64_t frames_dropped = 0;  ///< ... dropped because a client's buffer was full
    std::uint64_t bytes_sent = 0;
    std::uint64_t clients_accepted = 0;
    std::uint64_t clients_refused = 0;  ///< bad handshake or too many clients
    std::uint64_t clients_closed_bad_input = 0;
    std::size_t clients_now = 0;
};

class Server {
  public:
    /// Binds and listens. Throws ConfigError for a bad host, RuntimeError if the port is taken.
    Server(ServerOptions options, std::vector<Channel> channels);
    ~Server();
    Server(const Server&) = delete;
    Server& operator=(const Server&) = delete;

    [[nodiscard]] std::uint16_t port() const noexcept;
    /// Thread-safe. Queues `data` as a messageData frame for every subscription of the channel.
    void publish(std::uint32_t channel_id, std::uint64_t log_time_ns, std::string_view data);
    /// Serves clients until `stop()` returns true (checked at least every 50 ms), then closes
    /// every client with 1001 (going away).
    void run(const std::function<bool()>& stop);
    [[nodiscard]] ServerStats stats() const;

    struct Impl;

  private:
    std::unique_ptr<Impl> impl_;
};

}  // namespace swarm::recorder::foxglove
