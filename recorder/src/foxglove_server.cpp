#include "swarm/recorder/foxglove_server.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>

#include "swarm/common/error.hpp"
#include "swarm/recorder/websocket.hpp"

namespace swarm::recorder::foxglove {

using nlohmann::json;

namespace {

constexpr std::size_t kMaxEntries = 1024;

const std::set<std::string>& unsupported_ops() {
    // Ops of the spec that need a capability (clientPublish, parameters, services, assets,
    // connectionGraph) we do not advertise.
    static const std::set<std::string> ops{"advertise",
                                           "unadvertise",
                                           "getParameters",
                                           "setParameters",
                                           "subscribeParameterUpdates",
                                           "unsubscribeParameterUpdates",
                                           "subscribeConnectionGraph",
                                           "unsubscribeConnectionGraph",
                                           "fetchAsset"};
    return ops;
}

bool get_u32(const json& j, const char* key, std::uint32_t& out) {
    const auto it = j.find(key);
    if (it == j.end() || !it->is_number_unsigned()) return false;
    const auto v = it->get<std::uint64_t>();
    if (v > 0xFFFFFFFFu) return false;
    out = static_cast<std::uint32_t>(v);
    return true;
}

}  // namespace

ClientMessage parse_client_message(std::string_view text) {
    json j;
    try {
        j = json::parse(text);
    } catch (const json::exception& e) {
        return BadMessage{ws::close_code::kInvalidPayload, std::string("not JSON: ") + e.what()};
    }
    auto bad = [](std::string why) {
        return BadMessage{ws::close_code::kPolicyViolation, std::move(why)};
    };
    if (!j.is_object()) return bad("a client message must be a JSON object");
    const auto op_it = j.find("op");
    if (op_it == j.end() || !op_it->is_string()) return bad("no string member \"op\"");
    const std::string op = op_it->get<std::string>();
    if (op == "subscribe") {
        const auto s = j.find("subscriptions");
        if (s == j.end() || !s->is_array()) return bad("subscribe: no array \"subscriptions\"");
        if (s->size() > kMaxEntries) return bad("subscribe: more than 1024 subscriptions");
        Subscribe out;
        for (const auto& e : *s) {
            std::uint32_t id = 0, ch = 0;
            if (!e.is_object() || !get_u32(e, "id", id) || !get_u32(e, "channelId", ch)) {
                return bad("subscribe: an entry without unsigned 32-bit \"id\" and \"channelId\"");
            }
            out.subscriptions.emplace_back(id, ch);
        }
        return out;
    }
    if (op == "unsubscribe") {
        const auto s = j.find("subscriptionIds");
        if (s == j.end() || !s->is_array()) return bad("unsubscribe: no array \"subscriptionIds\"");
        if (s->size() > kMaxEntries) return bad("unsubscribe: more than 1024 ids");
        Unsubscribe out;
        for (const auto& e : *s) {
            if (!e.is_number_unsigned() || e.get<std::uint64_t>() > 0xFFFFFFFFu) {
                return bad("unsubscribe: an id that is not an unsigned 32-bit integer");
            }
            out.subscription_ids.push_back(static_cast<std::uint32_t>(e.get<std::uint64_t>()));
        }
        return out;
    }
    if (unsupported_ops().count(op)) return Unsupported{op};
    return bad("unknown op \"" + op.substr(0, 64) + "\"");
}

std::string server_info_json(const std::string& name, const std::string& session) {
    return json{{"op", "serverInfo"},
                {"name", name},
                {"capabilities", json::array()},
                {"supportedEncodings", json::array()},
                {"metadata", json::object()},
                {"sessionId", session}}
        .dump();
}

std::string advertise_json(const std::vector<Channel>& channels) {
    json list = json::array();
    for (const auto& c : channels) {
        list.push_back({{"id", c.id},
                        {"topic", c.topic},
                        {"encoding", c.encoding},
                        {"schemaName", c.schema_name},
                        {"schema", c.schema},
                        {"schemaEncoding", c.schema_encoding}});
    }
    return json{{"op", "advertise"}, {"channels", std::move(list)}}.dump();
}

std::string status_json(int level, std::string_view message) {
    return json{{"op", "status"}, {"level", level}, {"message", std::string(message)}}.dump();
}

void message_data(std::vector<std::uint8_t>& out, std::uint32_t sub, std::uint64_t t,
                  std::string_view data) {
    out.push_back(0x01);
    for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::uint8_t>(sub >> (8 * i)));
    for (int i = 0; i < 8; ++i) out.push_back(static_cast<std::uint8_t>(t >> (8 * i)));
    out.insert(out.end(), data.begin(), data.end());
}

// ---- server -----------------------------------------------------------------------------------
struct Server::Impl {
    enum class State { kHandshake, kOpen, kClosing };
    struct Client {
        int fd = -1;
        std::string peer;
        State state = State::kHandshake;
        std::vector<std::uint8_t> in;
        std::vector<std::uint8_t> out;
        std::size_t out_sent = 0;                     // bytes of `out` already sent
        std::map<std::uint32_t, std::uint32_t> subs;  // subscription id -> channel id
        std::vector<std::uint8_t> message;            // fragments of a message being received
        bool in_message = false;
        ws::Opcode message_op = ws::Opcode::kText;
        std::uint64_t dropped = 0, dropped_logged = 0, queued = 0;
        std::chrono::steady_clock::time_point close_by{};
        std::chrono::steady_clock::time_point accepted{};
        [[nodiscard]] std::size_t pending() const { return out.size() - out_sent; }
    };

    ServerOptions o;
    std::vector<Channel> channels;
    std::set<std::uint32_t> channel_ids;
    int listen_fd = -1;
    int wake[2] = {-1, -1};
    std::uint16_t port = 0;
    mutable std::mutex mutex;  // clients, stats
    std::map<int, Client> clients;
    ServerStats st;
    std::vector<std::uint8_t> scratch;
    std::uint64_t next_session = 0;

    void log(int level, const std::string& s) const {
        if (o.log) o.log(level, s);
    }

    void queue_text(Client& c, std::string_view text) {
        ws::encode_frame(c.out, ws::Opcode::kText, text);
    }

    // Closes a client: a Close frame (open connections) or nothing more (handshake), then the
    // socket once the output is sent (at most 1 s later).
    void begin_close(Client& c, std::uint16_t code, const std::string& reason, bool bad_input) {
        if (c.state == State::kClosing) return;
        if (c.state == State::kOpen) ws::encode_close(c.out, code, reason);
        c.state = State::kClosing;
        c.close_by = std::chrono::steady_clock::now() + std::chrono::seconds(1);
        ::shutdown(c.fd, SHUT_RD);
        if (bad_input) ++st.clients_closed_bad_input;
        log(bad_input ? 1 : 0, "client " + c.peer + ": closing (" + std::to_string(code) + ": " +
                                   reason + "), " + std::to_string(c.queued) + " frames sent, " +
                                   std::to_string(c.dropped) + " dropped (slow client)");
    }

    void refuse(Client& c, int status, const char* what, const std::string& why) {
        c.out.clear();
        c.out_sent = 0;
        const std::string r = ws::http_error(status, what, why);
        c.out.assign(r.begin(), r.end());
        c.state = State::kClosing;
        c.close_by = std::chrono::steady_clock::now() + std::chrono::seconds(1);
        ++st.clients_refused;
        log(1, "client " + c.peer + ": refused (" + std::to_string(status) + " " + why + ")");
    }

    void on_handshake(Client& c) {
        const std::string_view text(reinterpret_cast<const char*>(c.in.data()), c.in.size());
        const auto r = ws::parse_handshake(text, kSubprotocol);
        if (r.status == ws::HandshakeResult::Status::kNeedMore) return;
        if (r.status == ws::HandshakeResult::Status::kError) {
            refuse(c, 400, "Bad Request", r.error);
            return;
        }
        c.in.erase(c.in.begin(), c.in.begin() + static_cast<std::ptrdiff_t>(r.consumed));
        const std::string resp = ws::handshake_response(r.request, kSubprotocol);
        c.out.insert(c.out.end(), resp.begin(), resp.end());
        c.state = State::kOpen;
        ++st.clients_accepted;
        queue_text(c, server_info_json(o.name, std::to_string(next_session++)));
        queue_text(c, advertise_json(channels));
        log(0, "client " + c.peer + ": connected (" + r.request.path + ")");
    }

    void on_text(Client& c, std::string_view text) {
        if (!ws::valid_utf8(text)) {
            begin_close(c, ws::close_code::kInvalidPayload, "text message is not UTF-8", true);
            return;
        }
        const ClientMessage m = parse_client_message(text);
        if (const auto* s = std::get_if<Subscribe>(&m)) {
            for (const auto& [id, ch] : s->subscriptions) {
                if (!channel_ids.count(ch)) {
                    queue_text(c,
                               status_json(1, "subscribe: unknown channel " + std::to_string(ch)));
                } else if (c.subs.count(id)) {
                    queue_text(c, status_json(1, "subscribe: subscription id " +
                                                     std::to_string(id) + " is in use"));
                } else {
                    c.subs[id] = ch;
                }
            }
        } else if (const auto* u = std::get_if<Unsubscribe>(&m)) {
            for (const auto id : u->subscription_ids) c.subs.erase(id);
        } else if (const auto* n = std::get_if<Unsupported>(&m)) {
            queue_text(c, status_json(1, "op \"" + n->op +
                                             "\" is not supported by this server "
                                             "(no capability advertised)"));
        } else {
            const auto& b = std::get<BadMessage>(m);
            begin_close(c, b.close_code, b.reason, true);
        }
    }

    void on_frames(Client& c) {
        std::size_t at = 0;
        while (c.state == State::kOpen && at < c.in.size()) {
            const auto r =
                ws::decode_frame(std::span<const std::uint8_t>(c.in.data() + at, c.in.size() - at),
                                 o.max_client_message);
            if (r.status == ws::DecodeResult::Status::kNeedMore) break;
            if (r.status == ws::DecodeResult::Status::kError) {
                begin_close(c, r.close_code, r.error, true);
                break;
            }
            at += r.consumed;
            const ws::Frame& f = r.frame;
            switch (f.opcode) {
                case ws::Opcode::kPing:
                    ws::encode_frame(c.out, ws::Opcode::kPong, f.payload);
                    break;
                case ws::Opcode::kPong:
                    break;
                case ws::Opcode::kClose: {
                    std::uint16_t code = ws::close_code::kNormal;
                    if (f.payload.size() >= 2)
                        code = static_cast<std::uint16_t>((f.payload[0] << 8) | f.payload[1]);
                    begin_close(c, code, "closed by the client", false);
                    break;
                }
                case ws::Opcode::kText:
                case ws::Opcode::kBinary:
                case ws::Opcode::kContinuation: {
                    if (f.opcode == ws::Opcode::kContinuation) {
                        if (!c.in_message) {
                            begin_close(c, ws::close_code::kProtocolError,
                                        "continuation frame without a message", true);
                            break;
                        }
                    } else {
                        if (c.in_message) {
                            begin_close(c, ws::close_code::kProtocolError,
                                        "new message inside a fragmented one", true);
                            break;
                        }
                        c.in_message = true;
                        c.message_op = f.opcode;
                        c.message.clear();
                    }
                    if (c.message.size() + f.payload.size() > o.max_client_message) {
                        begin_close(
                            c, ws::close_code::kTooBig,
                            "message over " + std::to_string(o.max_client_message) + " bytes",
                            true);
                        break;
                    }
                    c.message.insert(c.message.end(), f.payload.begin(), f.payload.end());
                    if (!f.fin) break;
                    c.in_message = false;
                    if (c.message_op == ws::Opcode::kBinary) {
                        begin_close(c, ws::close_code::kUnsupportedData,
                                    "binary client messages need the clientPublish capability, "
                                    "which this server does not advertise",
                                    true);
                        break;
                    }
                    on_text(c, std::string_view(reinterpret_cast<const char*>(c.message.data()),
                                                c.message.size()));
                    break;
                }
            }
        }
        c.in.erase(c.in.begin(),
                   c.in.begin() + static_cast<std::ptrdiff_t>(std::min(at, c.in.size())));
        // A client that does not read its pongs / statuses while sending more is cut off.
        if (c.state == State::kOpen && c.pending() > 2 * o.client_buffer_bytes) {
            begin_close(c, ws::close_code::kPolicyViolation, "client does not read", true);
        }
    }

    void on_readable(Client& c) {
        std::uint8_t buf[16384];
        for (;;) {
            const ssize_t n = ::recv(c.fd, buf, sizeof buf, 0);
            if (n > 0) {
                if (c.state == State::kClosing) continue;  // drain and ignore
                c.in.insert(c.in.end(), buf, buf + n);
                if (c.state == State::kHandshake) {
                    on_handshake(c);
                    if (c.state == State::kHandshake && c.in.size() > ws::kMaxHandshakeBytes) {
                        refuse(c, 400, "Bad Request", "handshake too large");
                    }
                }
                if (c.state == State::kOpen) on_frames(c);
                continue;
            }
            if (n == 0) {  // peer closed its side
                if (c.state != State::kClosing) {
                    log(0, "client " + c.peer + ": disconnected");
                    c.state = State::kClosing;
                    c.out.clear();
                    c.out_sent = 0;
                    c.close_by = std::chrono::steady_clock::now();
                }
                return;
            }
            if (errno == EINTR) continue;
            if (errno != EAGAIN && errno != EWOULDBLOCK) {
                log(1, "client " + c.peer + ": " + std::strerror(errno));
                c.state = State::kClosing;
                c.out.clear();
                c.out_sent = 0;
                c.close_by = std::chrono::steady_clock::now();
            }
            return;
        }
    }

    void on_writable(Client& c) {
        while (c.pending() > 0) {
            const ssize_t n =
                ::send(c.fd, c.out.data() + c.out_sent, c.pending(), MSG_NOSIGNAL | MSG_DONTWAIT);
            if (n > 0) {
                c.out_sent += static_cast<std::size_t>(n);
                st.bytes_sent += static_cast<std::uint64_t>(n);
                continue;
            }
            if (n < 0 && errno == EINTR) continue;
            if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) break;
            c.state = State::kClosing;  // EPIPE, ECONNRESET: gone
            c.out.clear();
            c.out_sent = 0;
            c.close_by = std::chrono::steady_clock::now();
            return;
        }
        if (c.out_sent == c.out.size()) {
            c.out.clear();
            c.out_sent = 0;
        } else if (c.out_sent > (1u << 20)) {
            c.out.erase(c.out.begin(), c.out.begin() + static_cast<std::ptrdiff_t>(c.out_sent));
            c.out_sent = 0;
        }
    }

    void accept_clients() {
        for (;;) {
            sockaddr_in a{};
            socklen_t len = sizeof a;
            const int fd = ::accept4(listen_fd, reinterpret_cast<sockaddr*>(&a), &len,
                                     SOCK_NONBLOCK | SOCK_CLOEXEC);
            if (fd < 0) return;
            const int one = 1;
            ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
            char ip[INET_ADDRSTRLEN] = {};
            ::inet_ntop(AF_INET, &a.sin_addr, ip, sizeof ip);
            Client c;
            c.fd = fd;
            c.accepted = std::chrono::steady_clock::now();
            c.peer = std::string(ip) + ":" + std::to_string(ntohs(a.sin_port));
            std::size_t open = 0;
            for (const auto& [f, other] : clients) open += other.state != State::kClosing;
            auto& ref = clients.emplace(fd, std::move(c)).first->second;
            if (open >= o.max_clients) {
                refuse(ref, 503, "Service Unavailable",
                       "at most " + std::to_string(o.max_clients) + " clients");
            }
        }
    }

    void close_client(std::map<int, Client>::iterator it) {
        ::close(it->second.fd);
        clients.erase(it);
    }
};

Server::Server(ServerOptions options, std::vector<Channel> channels)
    : impl_(std::make_unique<Impl>()) {
    Impl& s = *impl_;
    s.o = std::move(options);
    s.channels = std::move(channels);
    for (const auto& c : s.channels) s.channel_ids.insert(c.id);
    in_addr addr{};
    if (::inet_pton(AF_INET, s.o.host.c_str(), &addr) != 1) {
        throw ConfigError("--host '" + s.o.host + "': not an IPv4 address");
    }
    s.listen_fd = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    if (s.listen_fd < 0) throw RuntimeError(std::string("socket: ") + std::strerror(errno));
    const int one = 1;
    ::setsockopt(s.listen_fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    sockaddr_in sa{};
    sa.sin_family = AF_INET;
    sa.sin_port = htons(s.o.port);
    sa.sin_addr = addr;
    if (::bind(s.listen_fd, reinterpret_cast<sockaddr*>(&sa), sizeof sa) != 0 ||
        ::listen(s.listen_fd, 16) != 0) {
        const std::string why = std::strerror(errno);
        ::close(s.listen_fd);
        throw RuntimeError("cannot listen on " + s.o.host + ":" + std::to_string(s.o.port) + ": " +
                           why);
    }
    socklen_t len = sizeof sa;
    ::getsockname(s.listen_fd, reinterpret_cast<sockaddr*>(&sa), &len);
    s.port = ntohs(sa.sin_port);
    if (::pipe2(s.wake, O_NONBLOCK | O_CLOEXEC) != 0) {
        ::close(s.listen_fd);
        throw RuntimeError(std::string("pipe: ") + std::strerror(errno));
    }
}

Server::~Server() {
    for (auto& [fd, c] : impl_->clients) ::close(fd);
    if (impl_->listen_fd >= 0) ::close(impl_->listen_fd);
    for (int fd : impl_->wake) {
        if (fd >= 0) ::close(fd);
    }
}

std::uint16_t Server::port() const noexcept { return impl_->port; }

void Server::publish(std::uint32_t channel_id, std::uint64_t log_time_ns, std::string_view data) {
    Impl& s = *impl_;
    bool wake = false;
    {
        std::lock_guard lock(s.mutex);
        ++s.st.published;
        for (auto& [fd, c] : s.clients) {
            if (c.state != Impl::State::kOpen) continue;
            for (const auto& [sub, ch] : c.subs) {
                if (ch != channel_id) continue;
                // Frame header (<= 10 B) + messageData header (13 B) + data.
                if (c.pending() + data.size() + 23 > s.o.client_buffer_bytes) {
                    ++c.dropped;
                    ++s.st.frames_dropped;
                    continue;
                }
                s.scratch.clear();
                message_data(s.scratch, sub, log_time_ns, data);
                wake = wake || c.pending() == 0;
                ws::encode_frame(c.out, ws::Opcode::kBinary, s.scratch);
                ++c.queued;
                ++s.st.frames_queued;
            }
        }
    }
    if (wake) {
        const char b = 1;
        [[maybe_unused]] const auto n = ::write(s.wake[1], &b, 1);  // full pipe: already woken
    }
}

void Server::run(const std::function<bool()>& stop) {
    Impl& s = *impl_;
    std::vector<pollfd> fds;
    auto last_drop_log = std::chrono::steady_clock::now();
    while (!stop()) {
        fds.clear();
        fds.push_back({s.listen_fd, POLLIN, 0});
        fds.push_back({s.wake[0], POLLIN, 0});
        {
            std::lock_guard lock(s.mutex);
            for (const auto& [fd, c] : s.clients) {
                // A closing client is only written to (its read side is shut down).
                short ev = c.state == Impl::State::kClosing ? 0 : POLLIN;
                if (c.pending() > 0) ev |= POLLOUT;
                fds.push_back({fd, ev, 0});
            }
        }
        const int n = ::poll(fds.data(), fds.size(), 50);
        if (n < 0 && errno != EINTR)
            throw RuntimeError(std::string("poll: ") + std::strerror(errno));
        char drain[256];
        while (::read(s.wake[0], drain, sizeof drain) > 0) {
        }
        std::lock_guard lock(s.mutex);
        if (n > 0 && (fds[0].revents & POLLIN)) s.accept_clients();
        for (std::size_t i = 2; n > 0 && i < fds.size(); ++i) {
            auto it = s.clients.find(fds[i].fd);
            if (it == s.clients.end()) continue;
            if (fds[i].revents & (POLLIN | POLLHUP | POLLERR)) s.on_readable(it->second);
        }
        const auto now = std::chrono::steady_clock::now();
        const bool log_drops = now - last_drop_log >= std::chrono::seconds(5);
        if (log_drops) last_drop_log = now;
        for (auto it = s.clients.begin(); it != s.clients.end();) {
            Impl::Client& c = it->second;
            if (c.pending() > 0) s.on_writable(c);
            if (log_drops && c.dropped != c.dropped_logged) {
                s.log(1, "client " + c.peer + ": " + std::to_string(c.dropped - c.dropped_logged) +
                             " messages dropped in the last 5 s (it reads too slowly)");
                c.dropped_logged = c.dropped;
            }
            if (c.state == Impl::State::kHandshake &&
                now - c.accepted > std::chrono::milliseconds(s.o.handshake_timeout_ms)) {
                s.refuse(c, 408, "Request Timeout", "no complete handshake in time");
            }
            if (c.state == Impl::State::kClosing && (c.pending() == 0 || now >= c.close_by)) {
                auto next = std::next(it);
                s.close_client(it);
                it = next;
            } else {
                ++it;
            }
        }
    }
    // Going away: a Close frame to every open client, a short moment to send it.
    std::lock_guard lock(s.mutex);
    for (auto& [fd, c] : s.clients) {
        if (c.state == Impl::State::kOpen) {
            s.begin_close(c, ws::close_code::kGoingAway, "server shutting down", false);
        }
        s.on_writable(c);
        ::close(fd);
    }
    s.clients.clear();
}

ServerStats Server::stats() const {
    std::lock_guard lock(impl_->mutex);
    ServerStats out = impl_->st;
    out.clients_now = impl_->clients.size();
    return out;
}

}  // namespace swarm::recorder::foxglove
