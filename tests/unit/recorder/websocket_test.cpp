// RFC 6455 pieces (handshake, frames) and the Foxglove WebSocket protocol's client-message parser,
// on the RFC's own example and on bad input; plus the server end to end over a loopback socket
// (handshake, serverInfo/advertise, subscribe, a messageData frame, bad input closing the client,
// a slow client's frames dropped instead of queued).
#include "swarm/recorder/websocket.hpp"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstring>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "swarm/recorder/foxglove_server.hpp"

namespace {

using namespace swarm::recorder;
using Bytes = std::vector<std::uint8_t>;

std::string hex(const std::array<std::uint8_t, 20>& d) {
    static const char* k = "0123456789abcdef";
    std::string s;
    for (auto b : d) {
        s += k[b >> 4];
        s += k[b & 15];
    }
    return s;
}

Bytes bytes(std::string_view s) { return Bytes(s.begin(), s.end()); }

TEST(WebSocket, Sha1KnownAnswers) {
    // FIPS 180 examples.
    EXPECT_EQ(hex(ws::sha1("abc")), "a9993e364706816aba3e25717850c26c9cd0d89d");
    EXPECT_EQ(hex(ws::sha1("")), "da39a3ee5e6b4b0d3255bfef95601890afd80709");
    EXPECT_EQ(hex(ws::sha1("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq")),
              "84983e441c3bd26ebaae4aa1f95129e5e54670f1");
    EXPECT_EQ(hex(ws::sha1(std::string(1000000, 'a'))), "34aa973cd4c4daa4f61eeb2bdbad27316534016f");
}

TEST(WebSocket, Base64) {
    EXPECT_EQ(ws::base64(bytes("")), "");
    EXPECT_EQ(ws::base64(bytes("f")), "Zg==");
    EXPECT_EQ(ws::base64(bytes("fo")), "Zm8=");
    EXPECT_EQ(ws::base64(bytes("foo")), "Zm9v");
    EXPECT_EQ(ws::base64(bytes("foobar")), "Zm9vYmFy");
}

TEST(WebSocket, AcceptKeyOfRfc6455Example) {
    // RFC 6455 section 1.3.
    EXPECT_EQ(ws::accept_key("dGhlIHNhbXBsZSBub25jZQ=="), "s3pPLMBiTxaQ9kYGzzhZRbK+xOo=");
}

const char* kGoodRequest =
    "GET /chat HTTP/1.1\r\nHost: server.example.com\r\nUpgrade: websocket\r\n"
    "Connection: keep-alive, Upgrade\r\nSec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n"
    "Sec-WebSocket-Protocol: chat, foxglove.websocket.v1\r\nSec-WebSocket-Version: 13\r\n\r\n";

TEST(WebSocket, HandshakeAccepted) {
    const auto r = ws::parse_handshake(kGoodRequest, foxglove::kSubprotocol);
    ASSERT_EQ(r.status, ws::HandshakeResult::Status::kOk) << r.error;
    EXPECT_EQ(r.request.path, "/chat");
    EXPECT_EQ(r.consumed, std::strlen(kGoodRequest));
    const auto resp = ws::handshake_response(r.request, foxglove::kSubprotocol);
    EXPECT_EQ(resp.rfind("HTTP/1.1 101 ", 0), 0u);
    EXPECT_NE(resp.find("Sec-WebSocket-Accept: s3pPLMBiTxaQ9kYGzzhZRbK+xOo=\r\n"),
              std::string::npos);
    EXPECT_NE(resp.find("Sec-WebSocket-Protocol: foxglove.websocket.v1\r\n"), std::string::npos);
    // Incomplete: wait for more.
    const std::string half(kGoodRequest, 40);
    EXPECT_EQ(ws::parse_handshake(half, foxglove::kSubprotocol).status,
              ws::HandshakeResult::Status::kNeedMore);
}

TEST(WebSocket, HandshakeRefusedWithReason) {
    auto refused = [](const std::string& req, const std::string& why) {
        const auto r = ws::parse_handshake(req, foxglove::kSubprotocol);
        EXPECT_EQ(r.status, ws::HandshakeResult::Status::kError) << req;
        EXPECT_NE(r.error.find(why), std::string::npos) << r.error;
    };
    std::string good = kGoodRequest;
    auto replace = [&](const std::string& from, const std::string& to) {
        std::string s = good;
        s.replace(s.find(from), from.size(), to);
        return s;
    };
    refused(replace("GET ", "POST "), "GET");
    refused(replace("HTTP/1.1\r\nHost", "HTTP/1.0\r\nHost"), "HTTP version");
    refused(replace("Upgrade: websocket", "Upgrade: h2c"), "Upgrade");
    refused(replace("keep-alive, Upgrade", "keep-alive"), "Connection");
    refused(replace("Version: 13", "Version: 8"), "Version");
    refused(replace("dGhlIHNhbXBsZSBub25jZQ==", "dGhlIHNhbXBsZQ=="), "16 bytes");
    refused(replace("dGhlIHNhbXBsZSBub25jZQ==", "!!!!!!!!!!!!!!!!!!!!!!=="), "16 bytes");
    refused(replace("chat, foxglove.websocket.v1", "chat"), "subprotocol");
    refused(replace("Host: server", "NoColonHere server"), "header");
    refused("\x16\x03\x01\x02\x00", "GET");                            // a TLS ClientHello
    refused("GET / HTTP/1.1\r\n" + std::string(9000, 'x'), "larger");  // never ends
}

TEST(WebSocket, FrameRoundTripAllLengths) {
    for (const std::size_t n : {0u, 1u, 125u, 126u, 127u, 65535u, 65536u, 70000u}) {
        Bytes payload(n);
        for (std::size_t i = 0; i < n; ++i) payload[i] = static_cast<std::uint8_t>(i * 7);
        Bytes wire;
        ws::encode_masked_frame(wire, ws::Opcode::kBinary, true, payload, {1, 2, 3, 4});
        const auto r = ws::decode_frame(wire, 1u << 20);
        ASSERT_EQ(r.status, ws::DecodeResult::Status::kFrame) << n << ": " << r.error;
        EXPECT_EQ(r.consumed, wire.size());
        EXPECT_EQ(r.frame.payload, payload);
        EXPECT_EQ(r.frame.opcode, ws::Opcode::kBinary);
        // Every strict prefix asks for more, never reads past the end.
        for (std::size_t cut : {std::size_t{0}, std::size_t{1}, wire.size() / 2, wire.size() - 1}) {
            if (cut >= wire.size()) continue;
            EXPECT_EQ(ws::decode_frame(std::span(wire.data(), cut), 1u << 20).status,
                      ws::DecodeResult::Status::kNeedMore);
        }
        Bytes server;
        ws::encode_frame(server, ws::Opcode::kText, payload);
        const auto s = ws::decode_server_frame(server, 1u << 20);
        ASSERT_EQ(s.status, ws::DecodeResult::Status::kFrame);
        EXPECT_EQ(s.frame.payload, payload);
        // Length encoding of RFC 6455 5.2: 7 bits, then 16, then 64.
        EXPECT_EQ(server.size() - n, n < 126 ? 2u : n <= 65535 ? 4u : 10u);
    }
}

TEST(WebSocket, Rfc6455MaskedHelloExample) {
    // RFC 6455 5.7: a single-frame masked text message "Hello".
    const Bytes wire{0x81, 0x85, 0x37, 0xfa, 0x21, 0x3d, 0x7f, 0x9f, 0x4d, 0x51, 0x58};
    const auto r = ws::decode_frame(wire, 1024);
    ASSERT_EQ(r.status, ws::DecodeResult::Status::kFrame);
    EXPECT_EQ(std::string(r.frame.payload.begin(), r.frame.payload.end()), "Hello");
    EXPECT_TRUE(r.frame.fin);
    // And the unmasked form from the server.
    Bytes out;
    ws::encode_frame(out, ws::Opcode::kText, std::string_view("Hello"));
    EXPECT_EQ(out, (Bytes{0x81, 0x05, 0x48, 0x65, 0x6c, 0x6c, 0x6f}));
}

TEST(WebSocket, BadFramesRefused) {
    auto err = [](const Bytes& wire, std::uint16_t code, const char* why, std::size_t max = 1024) {
        const auto r = ws::decode_frame(wire, max);
        EXPECT_EQ(r.status, ws::DecodeResult::Status::kError) << why;
        EXPECT_EQ(r.close_code, code) << r.error;
        EXPECT_NE(r.error.find(why), std::string::npos) << r.error;
    };
    err({0x81, 0x05, 'H', 'e', 'l', 'l', 'o'}, 1002, "unmasked");
    err({0xC1, 0x80, 0, 0, 0, 0}, 1002, "reserved");
    err({0x83, 0x80, 0, 0, 0, 0}, 1002, "opcode");
    err({0x09, 0x80, 0, 0, 0, 0}, 1002, "control");  // fragmented ping
    Bytes big_ping{0x89, 0xFE, 0x00, 0x7E};
    err(big_ping, 1002, "control");
    err({0x82, 0xFF, 0x80, 0, 0, 0, 0, 0, 0, 0}, 1002, "top bit");
    // Oversized: refused from the header alone, before the payload arrives.
    err({0x82, 0xFE, 0x10, 0x00}, 1009, "limit", 1024);
}

TEST(WebSocket, CloseFrameReasonCut) {
    Bytes out;
    ws::encode_close(out, 1008, std::string(300, 'x'));
    const auto r = ws::decode_server_frame(out, 1024);
    ASSERT_EQ(r.status, ws::DecodeResult::Status::kFrame);
    EXPECT_EQ(r.frame.opcode, ws::Opcode::kClose);
    EXPECT_LE(r.frame.payload.size(), 125u);
    EXPECT_EQ((r.frame.payload[0] << 8) | r.frame.payload[1], 1008);
}

TEST(WebSocket, Utf8Validation) {
    EXPECT_TRUE(ws::valid_utf8("plain"));
    EXPECT_TRUE(ws::valid_utf8("\xc3\xa4\xe2\x82\xac\xf0\x9f\x9a\x81"));  // a-umlaut, euro, U+1F681
    EXPECT_FALSE(ws::valid_utf8("\xc3"));                                 // truncated
    EXPECT_FALSE(ws::valid_utf8("\xc0\xaf"));                             // overlong '/'
    EXPECT_FALSE(ws::valid_utf8("\xed\xa0\x80"));                         // surrogate
    EXPECT_FALSE(ws::valid_utf8("\xff"));
}

TEST(FoxgloveProtocol, ParsesSubscribeAndUnsubscribe) {
    auto m = foxglove::parse_client_message(
        R"({"op":"subscribe","subscriptions":[{"id":0,"channelId":3},{"id":7,"channelId":1}]})");
    const auto* s = std::get_if<foxglove::Subscribe>(&m);
    ASSERT_NE(s, nullptr);
    ASSERT_EQ(s->subscriptions.size(), 2u);
    EXPECT_EQ(s->subscriptions[1], (std::pair<std::uint32_t, std::uint32_t>{7, 1}));
    m = foxglove::parse_client_message(R"({"op":"unsubscribe","subscriptionIds":[7,0]})");
    const auto* u = std::get_if<foxglove::Unsubscribe>(&m);
    ASSERT_NE(u, nullptr);
    EXPECT_EQ(u->subscription_ids, (std::vector<std::uint32_t>{7, 0}));
    m = foxglove::parse_client_message(R"({"op":"getParameters","parameterNames":[]})");
    ASSERT_NE(std::get_if<foxglove::Unsupported>(&m), nullptr);
}

TEST(FoxgloveProtocol, BadClientMessages) {
    auto bad = [](std::string_view text, std::uint16_t code, const char* why) {
        const auto m = foxglove::parse_client_message(text);
        const auto* b = std::get_if<foxglove::BadMessage>(&m);
        ASSERT_NE(b, nullptr) << text;
        EXPECT_EQ(b->close_code, code) << text;
        EXPECT_NE(b->reason.find(why), std::string::npos) << b->reason;
    };
    bad("{\"op\":", 1007, "not JSON");
    bad("", 1007, "not JSON");
    bad("[1,2]", 1008, "object");
    bad(R"({"subscriptions":[]})", 1008, "op");
    bad(R"({"op":5})", 1008, "op");
    bad(R"({"op":"launchMissiles"})", 1008, "unknown op");
    bad(R"({"op":"subscribe"})", 1008, "subscriptions");
    bad(R"({"op":"subscribe","subscriptions":[{"id":-1,"channelId":1}]})", 1008, "id");
    bad(R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":4294967296}]})", 1008, "id");
    bad(R"({"op":"subscribe","subscriptions":[{"id":1.5,"channelId":1}]})", 1008, "id");
    bad(R"({"op":"unsubscribe","subscriptionIds":["a"]})", 1008, "unsigned");
    std::string many = R"({"op":"unsubscribe","subscriptionIds":[)";
    for (int i = 0; i < 1100; ++i) many += (i ? "," : "") + std::to_string(i);
    bad(many + "]}", 1008, "1024");
}

TEST(FoxgloveProtocol, MessageDataLayout) {
    Bytes out;
    foxglove::message_data(out, 0x01020304u, 0x1122334455667788ull, "{}");
    EXPECT_EQ(out, (Bytes{0x01, 0x04, 0x03, 0x02, 0x01, 0x88, 0x77, 0x66, 0x55, 0x44, 0x33, 0x22,
                          0x11, '{', '}'}));
    const auto info = nlohmann::json::parse(foxglove::server_info_json("x", "1"));
    EXPECT_EQ(info["op"], "serverInfo");
    EXPECT_TRUE(info["capabilities"].is_array());
    const auto adv = nlohmann::json::parse(
        foxglove::advertise_json({{3, "swarm_state", "json", "swarm::State", "{}", "jsonschema"}}));
    EXPECT_EQ(adv["channels"][0]["id"], 3);
    EXPECT_EQ(adv["channels"][0]["schemaEncoding"], "jsonschema");
}

// ---- the server over a real loopback socket ---------------------------------------------------
class ServerTest : public ::testing::Test {
  protected:
    void start(std::size_t buffer = 1u << 20) {
        foxglove::ServerOptions o;
        o.port = 0;
        o.client_buffer_bytes = buffer;
        o.handshake_timeout_ms = 300;
        o.log = [this](int, const std::string& l) {
            std::lock_guard lock(log_mutex_);
            log_.push_back(l);
        };
        server_ = std::make_unique<foxglove::Server>(
            o, std::vector<foxglove::Channel>{{1, "swarm_state", "json", "swarm::State",
                                               R"({"type":"object"})", "jsonschema"}});
        thread_ = std::thread([this] { server_->run([this] { return stop_.load(); }); });
    }
    void TearDown() override {
        stop_ = true;
        if (thread_.joinable()) thread_.join();
        for (int fd : fds_) ::close(fd);
    }
    int connect_raw() {
        const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
        sockaddr_in a{};
        a.sin_family = AF_INET;
        a.sin_port = htons(server_->port());
        a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
        EXPECT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
        timeval tv{5, 0};
        ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
        fds_.push_back(fd);
        return fd;
    }
    static void send_all(int fd, const Bytes& b) {
        ASSERT_EQ(::send(fd, b.data(), b.size(), MSG_NOSIGNAL), static_cast<ssize_t>(b.size()));
    }
    static void send_text(int fd, std::string_view text) {
        Bytes f;
        ws::encode_masked_frame(f, ws::Opcode::kText, true, bytes(text), {9, 8, 7, 6});
        send_all(fd, f);
    }
    // Reads until `n` frames arrived (or the peer closed / 5 s passed).
    std::vector<ws::Frame> read_frames(int fd, Bytes& buf, std::size_t n) {
        std::vector<ws::Frame> out;
        for (;;) {
            for (;;) {
                const auto r = ws::decode_server_frame(buf, 1u << 24);
                if (r.status != ws::DecodeResult::Status::kFrame) break;
                out.push_back(r.frame);
                buf.erase(buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(r.consumed));
                if (out.size() >= n) return out;
            }
            std::uint8_t tmp[65536];
            const ssize_t k = ::recv(fd, tmp, sizeof tmp, 0);
            if (k <= 0) return out;
            buf.insert(buf.end(), tmp, tmp + k);
        }
    }
    int handshake(Bytes& buf) {
        const int fd = connect_raw();
        send_all(fd, bytes(kGoodRequest));
        // The 101 response, then frames.
        for (;;) {
            std::uint8_t tmp[4096];
            const ssize_t k = ::recv(fd, tmp, sizeof tmp, 0);
            EXPECT_GT(k, 0);
            if (k <= 0) return fd;
            buf.insert(buf.end(), tmp, tmp + k);
            const std::string s(buf.begin(), buf.end());
            const auto end = s.find("\r\n\r\n");
            if (end != std::string::npos) {
                EXPECT_EQ(s.rfind("HTTP/1.1 101", 0), 0u) << s;
                buf.erase(buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(end + 4));
                return fd;
            }
        }
    }
    bool logged(const std::string& what) {
        std::lock_guard lock(log_mutex_);
        for (const auto& l : log_) {
            if (l.find(what) != std::string::npos) return true;
        }
        return false;
    }
    void wait_subscribed() { std::this_thread::sleep_for(std::chrono::milliseconds(150)); }

    std::unique_ptr<foxglove::Server> server_;
    std::thread thread_;
    std::atomic<bool> stop_{false};
    std::vector<int> fds_;
    std::mutex log_mutex_;
    std::vector<std::string> log_;
};

TEST_F(ServerTest, InfoAdvertiseSubscribeMessageData) {
    start();
    Bytes buf;
    const int fd = handshake(buf);
    auto frames = read_frames(fd, buf, 2);
    ASSERT_EQ(frames.size(), 2u);
    const auto info = nlohmann::json::parse(frames[0].payload);
    EXPECT_EQ(info["op"], "serverInfo");
    const auto adv = nlohmann::json::parse(frames[1].payload);
    ASSERT_EQ(adv["op"], "advertise");
    EXPECT_EQ(adv["channels"][0]["topic"], "swarm_state");
    send_text(fd, R"({"op":"subscribe","subscriptions":[{"id":42,"channelId":1}]})");
    wait_subscribed();
    server_->publish(1, 123456789ull, R"({"id":3})");
    server_->publish(2, 1, "not advertised: nobody gets it");
    frames = read_frames(fd, buf, 1);
    ASSERT_EQ(frames.size(), 1u);
    EXPECT_EQ(frames[0].opcode, ws::Opcode::kBinary);
    Bytes want;
    foxglove::message_data(want, 42, 123456789ull, R"({"id":3})");
    EXPECT_EQ(frames[0].payload, want);
    // Ping -> pong with the same payload.
    Bytes ping;
    ws::encode_masked_frame(ping, ws::Opcode::kPing, true, bytes("hi"), {1, 1, 1, 1});
    send_all(fd, ping);
    frames = read_frames(fd, buf, 1);
    ASSERT_EQ(frames.size(), 1u);
    EXPECT_EQ(frames[0].opcode, ws::Opcode::kPong);
    EXPECT_EQ(frames[0].payload, bytes("hi"));
    // Unsubscribed: nothing more arrives; a subscribe to an unknown channel gets a warning.
    send_text(fd, R"({"op":"unsubscribe","subscriptionIds":[42]})");
    send_text(fd, R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":99}]})");
    wait_subscribed();
    server_->publish(1, 5, "{}");
    frames = read_frames(fd, buf, 1);
    ASSERT_EQ(frames.size(), 1u);
    EXPECT_EQ(frames[0].opcode, ws::Opcode::kText);
    EXPECT_NE(
        std::string(frames[0].payload.begin(), frames[0].payload.end()).find("unknown channel"),
        std::string::npos);
    EXPECT_EQ(server_->stats().frames_queued, 1u);
}

TEST_F(ServerTest, BadInputClosesTheClientWithAReason) {
    start();
    struct Case {
        Bytes send;
        std::uint16_t code;
    };
    Bytes unmasked{0x81, 0x02, '{', '}'};
    Bytes huge;
    ws::encode_masked_frame(huge, ws::Opcode::kText, true, Bytes(100000, ' '), {1, 2, 3, 4});
    Bytes notjson, unknown, binary;
    ws::encode_masked_frame(notjson, ws::Opcode::kText, true, bytes("{nope"), {1, 2, 3, 4});
    ws::encode_masked_frame(unknown, ws::Opcode::kText, true, bytes(R"({"op":"x"})"), {1, 2, 3, 4});
    ws::encode_masked_frame(binary, ws::Opcode::kBinary, true, bytes("\x01\x01"), {1, 2, 3, 4});
    for (const Case& c : {Case{unmasked, 1002}, Case{huge, 1009}, Case{notjson, 1007},
                          Case{unknown, 1008}, Case{binary, 1003}}) {
        Bytes buf;
        const int fd = handshake(buf);
        send_all(fd, c.send);
        const auto frames = read_frames(fd, buf, 3);
        ASSERT_EQ(frames.size(), 3u);
        EXPECT_EQ(frames[2].opcode, ws::Opcode::kClose);
        EXPECT_EQ((frames[2].payload[0] << 8) | frames[2].payload[1], c.code);
        // ... and the connection ends.
        std::uint8_t tmp[16];
        EXPECT_EQ(::recv(fd, tmp, sizeof tmp, 0), 0);
    }
    // A bad handshake gets HTTP 400 naming the reason.
    const int fd = connect_raw();
    send_all(fd, bytes("GET / HTTP/1.1\r\nHost: x\r\n\r\n"));
    char resp[512] = {};
    ASSERT_GT(::recv(fd, resp, sizeof resp - 1, 0), 0);
    EXPECT_EQ(std::string(resp).rfind("HTTP/1.1 400", 0), 0u);
    EXPECT_NE(std::string(resp).find("Upgrade"), std::string::npos);
    // A client that never completes its handshake is refused after the timeout (408).
    const int idle = connect_raw();
    send_all(idle, bytes("GET / HTTP/1.1\r\n"));
    char idle_resp[256] = {};
    ASSERT_GT(::recv(idle, idle_resp, sizeof idle_resp - 1, 0), 0);
    EXPECT_EQ(std::string(idle_resp).rfind("HTTP/1.1 408", 0), 0u);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    const auto st = server_->stats();
    EXPECT_EQ(st.clients_closed_bad_input, 5u);
    EXPECT_EQ(st.clients_refused, 2u);
    EXPECT_TRUE(logged("unmasked client frame"));
    // The server still serves.
    Bytes buf;
    const int ok = handshake(buf);
    EXPECT_EQ(read_frames(ok, buf, 2).size(), 2u);
}

TEST_F(ServerTest, SlowClientGetsFramesDroppedNotQueued) {
    const std::size_t limit = 256u << 10;
    start(limit);
    Bytes buf;
    const int fd = handshake(buf);
    int small = 4096;  // a small receive window so that the kernel buffers stay small too
    ::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &small, sizeof small);
    ASSERT_EQ(read_frames(fd, buf, 2).size(), 2u);
    send_text(fd, R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":1}]})");
    wait_subscribed();
    const std::string payload(10000, 'x');
    for (int i = 0; i < 4000; ++i) server_->publish(1, static_cast<std::uint64_t>(i), payload);
    const auto st = server_->stats();
    // 40 MB offered to a client that reads nothing: the buffer holds 256 KiB, the kernel's
    // loopback socket buffers a few MB more; the rest is dropped, not queued.
    EXPECT_GT(st.frames_dropped, 2000u);
    EXPECT_EQ(st.frames_queued + st.frames_dropped, 4000u);
    EXPECT_LT(st.frames_queued * payload.size(), limit + (16u << 20));
}

}  // namespace
