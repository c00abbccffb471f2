#include "dds/spdp_capture.hpp"

#include <cerrno>
#include <cstring>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include "dds/error.hpp"

namespace pf::dds::detail {
namespace {

// RTPS 2.x constants (OMG DDSI-RTPS spec, sections 8.3 and 9.4/9.6).
constexpr std::size_t kHeaderSize = 20;  // "RTPS", version, vendor id, guid prefix
constexpr std::uint8_t kSubmessageData = 0x15;
constexpr std::uint8_t kFlagLittleEndian = 0x01;
constexpr std::uint8_t kFlagInlineQos = 0x02;
constexpr std::uint8_t kFlagData = 0x04;
constexpr std::uint32_t kSpdpWriterEntityId = 0x000100c2;
constexpr std::uint16_t kPidSentinel = 0x0001;
constexpr std::uint16_t kPidDefaultUnicastLocator = 0x0031;
constexpr std::uint16_t kPidMetatrafficUnicastLocator = 0x0032;
constexpr std::uint16_t kPidMetatrafficMulticastLocator = 0x0033;
constexpr std::uint16_t kPidDefaultMulticastLocator = 0x0048;
constexpr std::size_t kLocatorSize = 24;  // kind, port, 16 address bytes
// Well-known port formula: PB + DG * domain + d1 + PG * participant_id.
constexpr std::uint32_t kPortBase = 7400, kDomainGain = 250, kParticipantGain = 2, kOffsetD1 = 10;

class Cursor {
public:
    Cursor(const std::uint8_t* data, std::size_t size, bool little_endian)
        : data_(data), size_(size), little_(little_endian) {}

    bool has(std::size_t n) const { return n <= size_ - pos_; }
    bool skip(std::size_t n) {
        if (!has(n)) return false;
        pos_ += n;
        return true;
    }
    bool u16(std::uint16_t& out) {
        if (!has(2)) return false;
        const std::uint8_t* p = data_ + pos_;
        out = little_ ? static_cast<std::uint16_t>(p[0] | p[1] << 8)
                      : static_cast<std::uint16_t>(p[1] | p[0] << 8);
        pos_ += 2;
        return true;
    }
    bool u32(std::uint32_t& out) {
        if (!has(4)) return false;
        const std::uint8_t* p = data_ + pos_;
        out = little_ ? (std::uint32_t{p[0]} | std::uint32_t{p[1]} << 8 | std::uint32_t{p[2]} << 16 |
                         std::uint32_t{p[3]} << 24)
                      : (std::uint32_t{p[3]} | std::uint32_t{p[2]} << 8 | std::uint32_t{p[1]} << 16 |
                         std::uint32_t{p[0]} << 24);
        pos_ += 4;
        return true;
    }
    const std::uint8_t* here() const { return data_ + pos_; }
    std::size_t left() const { return size_ - pos_; }

private:
    const std::uint8_t* data_;
    std::size_t size_;
    std::size_t pos_ = 0;
    bool little_;
};

// Skips an inline-QoS parameter list up to and including its sentinel.
bool skip_parameter_list(Cursor& c) {
    while (true) {
        std::uint16_t pid = 0, length = 0;
        if (!c.u16(pid) || !c.u16(length)) return false;
        if (pid == kPidSentinel) return true;
        if (!c.skip(length)) return false;
    }
}

bool parse_locator(const std::uint8_t* p, bool little_endian, eprosima::fastrtps::rtps::Locator_t& out) {
    Cursor c(p, kLocatorSize, little_endian);
    std::uint32_t kind = 0, port = 0;
    c.u32(kind);
    c.u32(port);
    out.kind = static_cast<std::int32_t>(kind);
    out.port = port;
    std::memcpy(out.address, c.here(), 16);
    return true;
}

std::optional<SpdpLocators> parse_participant_payload(const std::uint8_t* data, std::size_t size) {
    if (size < 4) return std::nullopt;
    // Encapsulation: 0x0002 PL_CDR_BE, 0x0003 PL_CDR_LE (big-endian on the wire), 2 option bytes.
    const std::uint16_t encapsulation = static_cast<std::uint16_t>(data[0] << 8 | data[1]);
    if (encapsulation != 0x0002 && encapsulation != 0x0003) return std::nullopt;
    Cursor c(data + 4, size - 4, encapsulation == 0x0003);
    SpdpLocators found;
    while (true) {
        std::uint16_t pid = 0, length = 0;
        if (!c.u16(pid) || !c.u16(length)) return std::nullopt;
        if (pid == kPidSentinel) return found;
        if (!c.has(length)) return std::nullopt;
        std::vector<eprosima::fastrtps::rtps::Locator_t>* target = nullptr;
        switch (pid) {
            case kPidMetatrafficUnicastLocator: target = &found.metatraffic_unicast; break;
            case kPidMetatrafficMulticastLocator: target = &found.metatraffic_multicast; break;
            case kPidDefaultUnicastLocator: target = &found.default_unicast; break;
            case kPidDefaultMulticastLocator: target = &found.default_multicast; break;
            default: break;
        }
        if (target != nullptr && length >= kLocatorSize) {
            eprosima::fastrtps::rtps::Locator_t locator;
            parse_locator(c.here(), encapsulation == 0x0003, locator);
            target->push_back(locator);
        }
        c.skip(length);
    }
}

}  // namespace

std::optional<SpdpLocators> parse_spdp_locators(const std::uint8_t* data, std::size_t size,
                                                const GuidPrefix& participant) {
    if (size < kHeaderSize || std::memcmp(data, "RTPS", 4) != 0) return std::nullopt;
    if (std::memcmp(data + 8, participant.data(), participant.size()) != 0) return std::nullopt;
    std::size_t pos = kHeaderSize;
    while (size - pos >= 4) {
        const std::uint8_t id = data[pos];
        const std::uint8_t flags = data[pos + 1];
        const bool little = (flags & kFlagLittleEndian) != 0;
        const std::uint16_t length = little ? static_cast<std::uint16_t>(data[pos + 2] | data[pos + 3] << 8)
                                            : static_cast<std::uint16_t>(data[pos + 3] | data[pos + 2] << 8);
        pos += 4;
        // Length 0 means "up to the end of the message" for the last submessage.
        const std::size_t body = (length == 0) ? size - pos : length;
        if (body > size - pos) return std::nullopt;
        if (id == kSubmessageData && (flags & kFlagData) != 0) {
            Cursor c(data + pos, body, little);
            std::uint16_t extra_flags = 0, to_inline_qos = 0;
            std::uint32_t reader_id = 0, writer_id = 0;
            if (c.u16(extra_flags) && c.u16(to_inline_qos) && c.has(to_inline_qos)) {
                Cursor ids(data + pos + 4, body - 4, false);  // entity ids are byte arrays
                if (ids.u32(reader_id) && ids.u32(writer_id) && writer_id == kSpdpWriterEntityId) {
                    c.skip(to_inline_qos);
                    if ((flags & kFlagInlineQos) == 0 || skip_parameter_list(c)) {
                        if (auto locators = parse_participant_payload(c.here(), c.left())) return locators;
                    }
                }
            }
        }
        pos += body;
    }
    return std::nullopt;
}

SpdpLocators capture_spdp_locators(std::uint32_t domain, const GuidPrefix& participant,
                                   std::chrono::milliseconds timeout) {
    const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    if (fd < 0) throw DdsError(std::string("SPDP capture: socket(): ") + std::strerror(errno));
    struct Closer {
        int fd;
        ~Closer() { ::close(fd); }
    } closer{fd};

    // Highest ids first: the ones least likely to belong to a live participant.
    bool bound = false;
    std::uint32_t port = 0;
    for (int id = 31; id >= 0 && !bound; --id) {
        port = kPortBase + kDomainGain * domain + kOffsetD1 + kParticipantGain * static_cast<std::uint32_t>(id);
        sockaddr_in address{};
        address.sin_family = AF_INET;
        address.sin_port = htons(static_cast<std::uint16_t>(port));
        address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
        bound = ::bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof(address)) == 0;
    }
    if (!bound) throw DdsError("SPDP capture: no free SPDP port on 127.0.0.1 for domain " + std::to_string(domain));

    const auto deadline = std::chrono::steady_clock::now() + timeout;
    std::vector<std::uint8_t> buffer(65536);
    while (true) {
        const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
        if (left.count() <= 0) break;
        pollfd pfd{fd, POLLIN, 0};
        const int ready = ::poll(&pfd, 1, static_cast<int>(left.count()));
        if (ready < 0 && errno != EINTR) throw DdsError(std::string("SPDP capture: poll(): ") + std::strerror(errno));
        if (ready <= 0) continue;
        const ssize_t n = ::recv(fd, buffer.data(), buffer.size(), 0);
        if (n <= 0) continue;
        if (auto locators = parse_spdp_locators(buffer.data(), static_cast<std::size_t>(n), participant)) {
            return *locators;
        }
    }
    throw DdsError("SPDP capture: no announcement of the participant reached 127.0.0.1:" +
                   std::to_string(port) + " within " + std::to_string(timeout.count()) + " ms");
}

}  // namespace pf::dds::detail
