#include "swarm/recorder/websocket.hpp"

#include <algorithm>
#include <cctype>
#include <cstring>

namespace swarm::recorder::ws {

namespace {

std::uint32_t rol(std::uint32_t v, int n) { return (v << n) | (v >> (32 - n)); }

std::string lower(std::string_view s) {
    std::string out(s);
    for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return out;
}

std::string_view trim(std::string_view s) {
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
    return s;
}

// Comma-separated header list, entries trimmed, empty entries left out.
std::vector<std::string> split_list(std::string_view s) {
    std::vector<std::string> out;
    while (!s.empty()) {
        const auto comma = s.find(',');
        const auto item = trim(s.substr(0, comma));
        if (!item.empty()) out.emplace_back(item);
        if (comma == std::string_view::npos) break;
        s.remove_prefix(comma + 1);
    }
    return out;
}

int base64_value(char c) {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+') return 62;
    if (c == '/') return 63;
    return -1;
}

// Length of the base64 text's decoded bytes, or -1 if it is not canonical padded base64.
long base64_decoded_size(std::string_view s) {
    if (s.empty() || s.size() % 4 != 0) return -1;
    std::size_t pad = 0;
    while (pad < 2 && s[s.size() - 1 - pad] == '=') ++pad;
    for (std::size_t i = 0; i + pad < s.size(); ++i) {
        if (base64_value(s[i]) < 0) return -1;
    }
    return static_cast<long>(s.size() / 4 * 3 - pad);
}

void put_header(std::vector<std::uint8_t>& out, Opcode op, bool fin, std::size_t n, bool masked) {
    out.push_back(static_cast<std::uint8_t>((fin ? 0x80 : 0x00) | static_cast<std::uint8_t>(op)));
    const std::uint8_t m = masked ? 0x80 : 0x00;
    if (n < 126) {
        out.push_back(static_cast<std::uint8_t>(m | n));
    } else if (n <= 0xFFFF) {
        out.push_back(m | 126);
        out.push_back(static_cast<std::uint8_t>(n >> 8));
        out.push_back(static_cast<std::uint8_t>(n));
    } else {
        out.push_back(m | 127);
        for (int i = 7; i >= 0; --i)
            out.push_back(static_cast<std::uint8_t>(std::uint64_t(n) >> (8 * i)));
    }
}

DecodeResult decode(std::span<const std::uint8_t> b, std::size_t max_payload, bool want_masked) {
    DecodeResult r;
    auto fail = [&](std::uint16_t code, std::string why) {
        r.status = DecodeResult::Status::kError;
        r.close_code = code;
        r.error = std::move(why);
        return r;
    };
    if (b.size() < 2) return r;
    const bool fin = (b[0] & 0x80) != 0;
    if (b[0] & 0x70) return fail(close_code::kProtocolError, "reserved bits set (no extension)");
    const std::uint8_t op = b[0] & 0x0F;
    const bool control = (op & 0x08) != 0;
    if (op != 0x0 && op != 0x1 && op != 0x2 && op != 0x8 && op != 0x9 && op != 0xA) {
        return fail(close_code::kProtocolError, "unknown opcode " + std::to_string(op));
    }
    const bool masked = (b[1] & 0x80) != 0;
    if (masked != want_masked) {
        return fail(close_code::kProtocolError,
                    want_masked ? "unmasked client frame" : "masked server frame");
    }
    std::uint64_t len = b[1] & 0x7F;
    std::size_t at = 2;
    if (len == 126) {
        if (b.size() < 4) return r;
        len = (std::uint64_t(b[2]) << 8) | b[3];
        at = 4;
    } else if (len == 127) {
        if (b.size() < 10) return r;
        len = 0;
        for (int i = 0; i < 8; ++i) len = (len << 8) | b[2 + i];
        if (len >> 63)
            return fail(close_code::kProtocolError, "64-bit length with the top bit set");
        at = 10;
    }
    if (control && (len > 125 || !fin)) {
        return fail(close_code::kProtocolError, "control frame fragmented or over 125 bytes");
    }
    if (len > max_payload) {
        return fail(close_code::kTooBig, "frame of " + std::to_string(len) + " bytes (limit " +
                                             std::to_string(max_payload) + ")");
    }
    std::array<std::uint8_t, 4> mask{};
    if (masked) {
        if (b.size() < at + 4) return r;
        std::copy_n(b.begin() + static_cast<std::ptrdiff_t>(at), 4, mask.begin());
        at += 4;
    }
    if (b.size() - at < len) return r;
    r.frame.fin = fin;
    r.frame.opcode = static_cast<Opcode>(op);
    r.frame.payload.assign(b.begin() + static_cast<std::ptrdiff_t>(at),
                           b.begin() + static_cast<std::ptrdiff_t>(at + len));
    if (masked) {
        for (std::size_t i = 0; i < r.frame.payload.size(); ++i) r.frame.payload[i] ^= mask[i % 4];
    }
    r.consumed = at + static_cast<std::size_t>(len);
    r.status = DecodeResult::Status::kFrame;
    return r;
}

}  // namespace

std::array<std::uint8_t, 20> sha1(std::string_view data) {
    std::uint32_t h[5] = {0x67452301, 0xEFCDAB89, 0x98BADCFE, 0x10325476, 0xC3D2E1F0};
    std::vector<std::uint8_t> m(data.begin(), data.end());
    const std::uint64_t bits = std::uint64_t(data.size()) * 8;
    m.push_back(0x80);
    while (m.size() % 64 != 56) m.push_back(0);
    for (int i = 7; i >= 0; --i) m.push_back(static_cast<std::uint8_t>(bits >> (8 * i)));
    for (std::size_t blk = 0; blk < m.size(); blk += 64) {
        std::uint32_t w[80];
        for (int i = 0; i < 16; ++i) {
            const std::uint8_t* p = &m[blk + 4 * static_cast<std::size_t>(i)];
            w[i] = (std::uint32_t(p[0]) << 24) | (std::uint32_t(p[1]) << 16) |
                   (std::uint32_t(p[2]) << 8) | p[3];
        }
        for (int i = 16; i < 80; ++i) w[i] = rol(w[i - 3] ^ w[i - 8] ^ w[i - 14] ^ w[i - 16], 1);
        std::uint32_t a = h[0], b = h[1], c = h[2], d = h[3], e = h[4];
        for (int i = 0; i < 80; ++i) {
            std::uint32_t f, k;
            if (i < 20) {
                f = (b & c) | (~b & d);
                k = 0x5A827999;
            } else if (i < 40) {
                f = b ^ c ^ d;
                k = 0x6ED9EBA1;
            } else if (i < 60) {
                f = (b & c) | (b & d) | (c & d);
                k = 0x8F1BBCDC;
            } else {
                f = b ^ c ^ d;
                k = 0xCA62C1D6;
            }
            const std::uint32_t t = rol(a, 5) + f + e + k + w[i];
            e = d;
            d = c;
            c = rol(b, 30);
            b = a;
            a = t;
        }
        h[0] += a;
        h[1] += b;
        h[2] += c;
        h[3] += d;
        h[4] += e;
    }
    std::array<std::uint8_t, 20> out{};
    for (int i = 0; i < 5; ++i) {
        for (int j = 0; j < 4; ++j)
            out[4 * i + j] = static_cast<std::uint8_t>(h[i] >> (24 - 8 * j));
    }
    return out;
}

std::string base64(std::span<const std::uint8_t> b) {
    static constexpr char kAlphabet[] =
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    out.reserve((b.size() + 2) / 3 * 4);
    for (std::size_t i = 0; i < b.size(); i += 3) {
        const std::uint32_t v = (std::uint32_t(b[i]) << 16) |
                                (i + 1 < b.size() ? std::uint32_t(b[i + 1]) << 8 : 0) |
                                (i + 2 < b.size() ? std::uint32_t(b[i + 2]) : 0);
        out += kAlphabet[(v >> 18) & 63];
        out += kAlphabet[(v >> 12) & 63];
        out += i + 1 < b.size() ? kAlphabet[(v >> 6) & 63] : '=';
        out += i + 2 < b.size() ? kAlphabet[v & 63] : '=';
    }
    return out;
}

std::string accept_key(std::string_view client_key) {
    const auto digest = sha1(std::string(client_key) + "258EAFA5-E914-47DA-95CA-C5AB0DC85B11");
    return base64(digest);
}

HandshakeResult parse_handshake(std::string_view received, std::string_view subprotocol) {
    HandshakeResult r;
    auto fail = [&](std::string why) {
        r.status = HandshakeResult::Status::kError;
        r.error = std::move(why);
        return r;
    };
    const auto end = received.find("\r\n\r\n");
    if (end == std::string_view::npos) {
        if (received.size() > kMaxHandshakeBytes) {
            return fail("handshake larger than " + std::to_string(kMaxHandshakeBytes) + " bytes");
        }
        // Something that is not HTTP at all is refused before the limit.
        if (received.size() >= 4 && received.substr(0, 4) != "GET ") {
            return fail("not an HTTP GET request");
        }
        return r;
    }
    if (end + 4 > kMaxHandshakeBytes) {
        return fail("handshake larger than " + std::to_string(kMaxHandshakeBytes) + " bytes");
    }
    r.consumed = end + 4;
    std::string_view head = received.substr(0, end);
    const auto eol = head.find("\r\n");
    const std::string_view line = head.substr(0, eol);
    head.remove_prefix(eol == std::string_view::npos ? head.size() : eol + 2);
    // Request line: GET <target> HTTP/1.1
    const auto sp1 = line.find(' ');
    const auto sp2 = line.rfind(' ');
    if (sp1 == std::string_view::npos || sp2 == sp1) return fail("malformed request line");
    if (line.substr(0, sp1) != "GET") return fail("not an HTTP GET request");
    const auto version = line.substr(sp2 + 1);
    if (version != "HTTP/1.1") {
        return fail("HTTP version '" + std::string(version) + "' (need HTTP/1.1)");
    }
    r.request.path = std::string(line.substr(sp1 + 1, sp2 - sp1 - 1));
    while (!head.empty()) {
        const auto e = head.find("\r\n");
        const std::string_view h = head.substr(0, e);
        head.remove_prefix(e == std::string_view::npos ? head.size() : e + 2);
        const auto colon = h.find(':');
        if (colon == std::string_view::npos || colon == 0) return fail("malformed header line");
        const std::string name = lower(trim(h.substr(0, colon)));
        const std::string value(trim(h.substr(colon + 1)));
        auto [it, fresh] = r.request.headers.emplace(name, value);
        if (!fresh) it->second += ", " + value;  // repeated header = one comma-separated list
    }
    const auto& hs = r.request.headers;
    auto header = [&](const char* n) -> std::string {
        const auto it = hs.find(n);
        return it == hs.end() ? std::string() : it->second;
    };
    bool upgrade = false;
    for (const auto& v : split_list(header("upgrade")))
        upgrade = upgrade || lower(v) == "websocket";
    if (!upgrade) return fail("no 'Upgrade: websocket' header");
    bool connection = false;
    for (const auto& v : split_list(header("connection"))) {
        connection = connection || lower(v) == "upgrade";
    }
    if (!connection) return fail("no 'Connection: Upgrade' header");
    if (header("sec-websocket-version") != "13") {
        return fail("Sec-WebSocket-Version '" + header("sec-websocket-version") + "' (need 13)");
    }
    r.request.key = header("sec-websocket-key");
    if (base64_decoded_size(r.request.key) != 16) {
        return fail("Sec-WebSocket-Key is not 16 bytes in base64");
    }
    r.request.protocols = split_list(header("sec-websocket-protocol"));
    if (!subprotocol.empty() && std::find(r.request.protocols.begin(), r.request.protocols.end(),
                                          subprotocol) == r.request.protocols.end()) {
        return fail("the client does not offer the subprotocol " + std::string(subprotocol));
    }
    r.status = HandshakeResult::Status::kOk;
    return r;
}

std::string handshake_response(const Handshake& request, std::string_view subprotocol) {
    std::string s =
        "HTTP/1.1 101 Switching Protocols\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
        "Sec-WebSocket-Accept: " +
        accept_key(request.key) + "\r\n";
    if (!subprotocol.empty()) s += "Sec-WebSocket-Protocol: " + std::string(subprotocol) + "\r\n";
    return s + "\r\n";
}

std::string http_error(int status, std::string_view reason, std::string_view body) {
    std::string b(body);
    b += '\n';
    return "HTTP/1.1 " + std::to_string(status) + " " + std::string(reason) +
           "\r\nContent-Type: text/plain\r\nContent-Length: " + std::to_string(b.size()) +
           "\r\nConnection: close\r\n\r\n" + b;
}

void encode_frame(std::vector<std::uint8_t>& out, Opcode op, std::span<const std::uint8_t> p) {
    put_header(out, op, true, p.size(), false);
    out.insert(out.end(), p.begin(), p.end());
}

void encode_frame(std::vector<std::uint8_t>& out, Opcode op, std::string_view p) {
    encode_frame(
        out, op,
        std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(p.data()), p.size()));
}

void encode_close(std::vector<std::uint8_t>& out, std::uint16_t code, std::string_view reason) {
    std::vector<std::uint8_t> p{static_cast<std::uint8_t>(code >> 8),
                                static_cast<std::uint8_t>(code)};
    // Cut to 123 bytes without splitting a UTF-8 sequence.
    std::size_t n = std::min<std::size_t>(reason.size(), 123);
    while (n > 0 && n < reason.size() && (static_cast<unsigned char>(reason[n]) & 0xC0) == 0x80) {
        --n;
    }
    p.insert(p.end(), reason.begin(), reason.begin() + static_cast<std::ptrdiff_t>(n));
    encode_frame(out, Opcode::kClose, p);
}

void encode_masked_frame(std::vector<std::uint8_t>& out, Opcode op, bool fin,
                         std::span<const std::uint8_t> payload, std::array<std::uint8_t, 4> mask) {
    put_header(out, op, fin, payload.size(), true);
    out.insert(out.end(), mask.begin(), mask.end());
    for (std::size_t i = 0; i < payload.size(); ++i) out.push_back(payload[i] ^ mask[i % 4]);
}

DecodeResult decode_frame(std::span<const std::uint8_t> buffer, std::size_t max_payload) {
    return decode(buffer, max_payload, true);
}

DecodeResult decode_server_frame(std::span<const std::uint8_t> buffer, std::size_t max_payload) {
    return decode(buffer, max_payload, false);
}

bool valid_utf8(std::string_view s) {
    std::size_t i = 0;
    while (i < s.size()) {
        const auto c = static_cast<unsigned char>(s[i]);
        std::size_t n;
        std::uint32_t cp;
        if (c < 0x80) {
            ++i;
            continue;
        } else if ((c & 0xE0) == 0xC0) {
            n = 1;
            cp = c & 0x1F;
        } else if ((c & 0xF0) == 0xE0) {
            n = 2;
            cp = c & 0x0F;
        } else if ((c & 0xF8) == 0xF0) {
            n = 3;
            cp = c & 0x07;
        } else {
            return false;
        }
        for (std::size_t k = 1; k <= n; ++k) {
            if (i + k >= s.size()) return false;
            const auto cc = static_cast<unsigned char>(s[i + k]);
            if ((cc & 0xC0) != 0x80) return false;
            cp = (cp << 6) | (cc & 0x3F);
        }
        // Overlong forms, surrogates and code points above U+10FFFF are invalid.
        if ((n == 1 && cp < 0x80) || (n == 2 && cp < 0x800) || (n == 3 && cp < 0x10000) ||
            (cp >= 0xD800 && cp <= 0xDFFF) || cp > 0x10FFFF) {
            return false;
        }
        i += n + 1;
    }
    return true;
}

}  // namespace swarm::recorder::ws
