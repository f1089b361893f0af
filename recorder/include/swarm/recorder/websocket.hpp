#pragma once
// The pure parts of a small RFC 6455 (WebSocket) server: the opening handshake (SHA-1 and base64
// of the client's key), frame encoding (server frames: unmasked) and incremental frame decoding
// (client frames: masked). No sockets, no threads, no printing: the socket loop lives in
// foxglove_server.cpp. Written by us from RFC 6455 (docs/recording.md, "Live view": why not
// libwebsockets or websocketpp).

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace swarm::recorder::ws {

/// SHA-1 (FIPS 180-4) of `data`: 20 bytes. Only for the handshake's accept key (RFC 6455 4.2.2),
/// not for anything that needs collision resistance.
[[nodiscard]] std::array<std::uint8_t, 20> sha1(std::string_view data);
/// Standard base64 (RFC 4648, with '=' padding).
[[nodiscard]] std::string base64(std::span<const std::uint8_t> bytes);
/// Sec-WebSocket-Accept for a Sec-WebSocket-Key: base64(sha1(key + RFC 6455's GUID)).
[[nodiscard]] std::string accept_key(std::string_view client_key);

/// A parsed opening handshake (an HTTP/1.1 GET with the upgrade headers).
struct Handshake {
    std::string path;                            ///< request target, e.g. "/"
    std::map<std::string, std::string> headers;  ///< names lower-cased, values trimmed
    std::vector<std::string> protocols;          ///< Sec-WebSocket-Protocol entries, in order
    std::string key;                             ///< Sec-WebSocket-Key
};

struct HandshakeResult {
    enum class Status { kNeedMore, kOk, kError } status = Status::kNeedMore;
    Handshake request;
    std::size_t consumed = 0;  ///< bytes of the request (up to and including the blank line)
    std::string error;         ///< why the request is refused (kError)
};

/// Largest opening handshake accepted [B].
inline constexpr std::size_t kMaxHandshakeBytes = 8192;

/// Parses the opening handshake from the bytes received so far. kNeedMore until the blank line;
/// kError names what is wrong (not a GET, HTTP version, missing or bad Upgrade / Connection /
/// Sec-WebSocket-Key (16 bytes in base64) / Sec-WebSocket-Version 13, larger than
/// kMaxHandshakeBytes, or `subprotocol` not offered when non-empty).
[[nodiscard]] HandshakeResult parse_handshake(std::string_view received,
                                              std::string_view subprotocol);
/// The server's 101 response accepting `request` with `subprotocol` (empty = none).
[[nodiscard]] std::string handshake_response(const Handshake& request,
                                             std::string_view subprotocol);
/// A plain HTTP error response (e.g. 400 with the reason as the body); the server then closes.
[[nodiscard]] std::string http_error(int status, std::string_view reason, std::string_view body);

enum class Opcode : std::uint8_t {
    kContinuation = 0x0,
    kText = 0x1,
    kBinary = 0x2,
    kClose = 0x8,
    kPing = 0x9,
    kPong = 0xA,
};

/// Close status codes used here (RFC 6455 7.4.1).
namespace close_code {
inline constexpr std::uint16_t kNormal = 1000;
inline constexpr std::uint16_t kGoingAway = 1001;
inline constexpr std::uint16_t kProtocolError = 1002;
inline constexpr std::uint16_t kUnsupportedData = 1003;
inline constexpr std::uint16_t kInvalidPayload = 1007;
inline constexpr std::uint16_t kPolicyViolation = 1008;
inline constexpr std::uint16_t kTooBig = 1009;
}  // namespace close_code

/// Appends one unfragmented, unmasked (server-to-client) frame to `out`.
void encode_frame(std::vector<std::uint8_t>& out, Opcode op, std::span<const std::uint8_t> payload);
void encode_frame(std::vector<std::uint8_t>& out, Opcode op, std::string_view payload);
/// Appends a Close frame with a status code and a reason (cut to fit 125 bytes).
void encode_close(std::vector<std::uint8_t>& out, std::uint16_t code, std::string_view reason);
/// Appends a masked (client-to-server) frame; for tests and clients.
void encode_masked_frame(std::vector<std::uint8_t>& out, Opcode op, bool fin,
                         std::span<const std::uint8_t> payload, std::array<std::uint8_t, 4> mask);

struct Frame {
    bool fin = true;
    Opcode opcode = Opcode::kText;
    std::vector<std::uint8_t> payload;  ///< unmasked
};

struct DecodeResult {
    enum class Status { kNeedMore, kFrame, kError } status = Status::kNeedMore;
    Frame frame;
    std::size_t consumed = 0;      ///< bytes of `buffer` the frame took (kFrame)
    std::uint16_t close_code = 0;  ///< kError: the status code to close with
    std::string error;             ///< kError: why
};

/// Decodes one client frame from the start of `buffer`. Errors (the connection must be closed):
/// a reserved bit set (no extension is negotiated), an unknown opcode, an unmasked frame (clients
/// must mask), a control frame longer than 125 bytes or fragmented, a 64-bit length with the top
/// bit set, or a payload larger than `max_payload` (close code 1009). Never reads past `buffer`.
[[nodiscard]] DecodeResult decode_frame(std::span<const std::uint8_t> buffer,
                                        std::size_t max_payload);

/// Decodes a server (unmasked) frame; for tests and clients. Same errors, but a masked frame is
/// the error.
[[nodiscard]] DecodeResult decode_server_frame(std::span<const std::uint8_t> buffer,
                                               std::size_t max_payload);

/// True if `s` is valid UTF-8 (text frames must be, RFC 6455 8.1).
[[nodiscard]] bool valid_utf8(std::string_view s);

}  // namespace swarm::recorder::ws
