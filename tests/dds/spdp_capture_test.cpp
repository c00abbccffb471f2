// The SPDP parser reads untrusted datagrams: it must find the locators in a well-formed
// announcement and reject anything truncated or foreign without crashing.

#include <cstring>
#include <vector>

#include <gtest/gtest.h>

#include "dds/locators.hpp"
#include "dds/spdp_capture.hpp"

namespace pf::dds::test {
namespace {

using detail::GuidPrefix;

void put_u16le(std::vector<std::uint8_t>& b, std::uint16_t v) {
    b.push_back(static_cast<std::uint8_t>(v));
    b.push_back(static_cast<std::uint8_t>(v >> 8));
}
void put_u32le(std::vector<std::uint8_t>& b, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}
void put_locator(std::vector<std::uint8_t>& b, std::uint16_t pid, std::uint32_t kind, std::uint32_t port,
                 std::array<std::uint8_t, 4> ipv4) {
    put_u16le(b, pid);
    put_u16le(b, 24);
    put_u32le(b, kind);
    put_u32le(b, port);
    for (int i = 0; i < 12; ++i) b.push_back(0);
    b.insert(b.end(), ipv4.begin(), ipv4.end());
}

// RTPS header + DATA(p) from the SPDP writer, little endian, PL_CDR_LE payload.
std::vector<std::uint8_t> announcement(const GuidPrefix& prefix) {
    std::vector<std::uint8_t> payload{0x00, 0x03, 0x00, 0x00};
    put_locator(payload, 0x0032, 1, 7410, {127, 0, 0, 1});     // metatraffic unicast
    put_locator(payload, 0x0031, 16, 7411, {0, 0, 0, 0});      // default unicast, SHM
    put_locator(payload, 0x0048, 1, 7401, {239, 255, 0, 1});   // default multicast
    put_u16le(payload, 0x0015);                                // some other parameter
    put_u16le(payload, 4);
    put_u32le(payload, 0x00020001);
    put_u16le(payload, 0x0001);  // sentinel
    put_u16le(payload, 0);

    std::vector<std::uint8_t> body;
    put_u16le(body, 0);   // extra flags
    put_u16le(body, 16);  // octets to inline QoS
    for (std::uint8_t byte : {0x00, 0x01, 0x00, 0xc7}) body.push_back(byte);  // SPDP reader
    for (std::uint8_t byte : {0x00, 0x01, 0x00, 0xc2}) body.push_back(byte);  // SPDP writer
    put_u32le(body, 0);   // sequence number high
    put_u32le(body, 1);   // sequence number low
    body.insert(body.end(), payload.begin(), payload.end());

    std::vector<std::uint8_t> msg;
    for (std::uint8_t byte : {'R', 'T', 'P', 'S'}) msg.push_back(byte);
    for (std::uint8_t byte : {2, 3, 0x01, 0x0f}) msg.push_back(byte);  // version, vendor id
    for (std::uint8_t byte : prefix) msg.push_back(byte);
    msg.push_back(0x09);  // INFO_TS first, as real senders do
    msg.push_back(0x01);
    put_u16le(msg, 8);
    put_u32le(msg, 1);
    put_u32le(msg, 2);
    msg.push_back(0x15);
    msg.push_back(0x05);  // little endian + data
    put_u16le(msg, static_cast<std::uint16_t>(body.size()));
    msg.insert(msg.end(), body.begin(), body.end());
    return msg;
}

const GuidPrefix kPrefix{1, 15, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10};

TEST(SpdpParser, FindsEveryLocatorList) {
    const auto msg = announcement(kPrefix);
    const auto found = detail::parse_spdp_locators(msg.data(), msg.size(), kPrefix);
    ASSERT_TRUE(found.has_value());
    ASSERT_EQ(found->metatraffic_unicast.size(), 1u);
    EXPECT_EQ(locator_to_string(found->metatraffic_unicast[0]), "UDPv4:127.0.0.1:7410");
    ASSERT_EQ(found->default_unicast.size(), 1u);
    EXPECT_EQ(locator_to_string(found->default_unicast[0]), "SHM:7411");
    ASSERT_EQ(found->default_multicast.size(), 1u);
    EXPECT_EQ(locator_to_string(found->default_multicast[0]), "UDPv4:239.255.0.1:7401");  // expected: reported, not dropped
    EXPECT_TRUE(found->metatraffic_multicast.empty());
}

TEST(SpdpParser, IgnoresOtherParticipants) {
    const auto msg = announcement(kPrefix);
    GuidPrefix other = kPrefix;
    other[11] ^= 0xff;
    EXPECT_FALSE(detail::parse_spdp_locators(msg.data(), msg.size(), other).has_value());
}

TEST(SpdpParser, RejectsEveryTruncation) {
    const auto msg = announcement(kPrefix);
    for (std::size_t size = 0; size < msg.size(); ++size) {
        std::vector<std::uint8_t> cut(msg.begin(), msg.begin() + static_cast<std::ptrdiff_t>(size));
        EXPECT_FALSE(detail::parse_spdp_locators(cut.data(), cut.size(), kPrefix).has_value()) << size;
    }
}

TEST(SpdpParser, SurvivesCorruptLengths) {
    const auto msg = announcement(kPrefix);
    // Flip every byte after the header to 0xff in turn; any result is fine, a crash is not.
    for (std::size_t i = 20; i < msg.size(); ++i) {
        auto bad = msg;
        bad[i] = 0xff;
        (void)detail::parse_spdp_locators(bad.data(), bad.size(), kPrefix);
    }
    SUCCEED();
}

}  // namespace
}  // namespace pf::dds::test
