// Hard rule: nothing leaves loopback. Every locator a participant announces must be 127.0.0.1 or
// SHM, and there must be no multicast locator at all.

#include <algorithm>
#include <condition_variable>
#include <mutex>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <gtest/gtest.h>

#include "dds/locators.hpp"
#include "dds/participant.hpp"
#include "dds_test_support.hpp"

namespace pf::dds::test {
namespace {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;

// Read from the participant's own SPDP announcement on the wire, so nothing a receiver would
// filter out can hide here.
TEST_F(DdsTest, OwnAnnouncedLocatorsAreLoopbackOrShm) {
    Participant participant(claim_domain(100), "pf-test-locators");
    const auto locators = participant.announced_locators();
    ASSERT_FALSE(locators.empty());
    EXPECT_TRUE(std::any_of(locators.begin(), locators.end(),
                            [](const std::string& l) { return l.rfind("SHM:", 0) == 0; }))
        << "user data is meant to go over SHM";
    for (const auto& locator : locators) {
        // A multicast locator (any 224.0.0.0/4 group, SPDP's default included) fails this too.
        EXPECT_TRUE(is_loopback_or_shm(locator)) << locator;
    }
}

// Realtime processes carry user data over UDP on 127.0.0.1 only: a killed or stopped SHM reader
// would block their writers (participant_profile_for). Lockstep keeps SHM.
TEST_F(DdsTest, RealtimeParticipantsAnnounceNoShmLocator) {
    const std::uint32_t domain = claim_domain(119);
    Participant realtime(domain, "pf-test-realtime", participant_profile_for(QosSet::Realtime));
    Participant recorder(domain, "pf-test-recorder", participant_profile_for(QosSet::RealtimeRecorder));
    for (const Participant* p : {&realtime, &recorder}) {
        const auto locators = p->announced_locators();
        ASSERT_FALSE(locators.empty());
        for (const auto& locator : locators) {
            EXPECT_EQ(locator.rfind("UDPv4:127.0.0.1:", 0), 0u) << locator;
        }
    }
    EXPECT_STREQ(participant_profile_for(QosSet::Lockstep), kDefaultParticipantProfile);
}

// What a second, independent participant learns in SPDP about the first one.
class DiscoveryRecorder final : public fdds::DomainParticipantListener {
public:
    explicit DiscoveryRecorder(eprosima::fastrtps::rtps::GUID_t target) : target_(target) {}

    void on_participant_discovery(fdds::DomainParticipant*, ParticipantDiscoveryInfo&& info) override {
        if (info.info.m_guid != target_ ||
            info.status != ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT) {
            return;
        }
        std::lock_guard<std::mutex> lock(mutex_);
        metatraffic_ = info.info.metatraffic_locators;
        default_ = info.info.default_locators;
        found_ = true;
        changed_.notify_all();
    }

    bool wait() {
        std::unique_lock<std::mutex> lock(mutex_);
        return changed_.wait_for(lock, kGuard, [&] { return found_; });
    }

    eprosima::fastrtps::rtps::RemoteLocatorList metatraffic_;
    eprosima::fastrtps::rtps::RemoteLocatorList default_;

private:
    eprosima::fastrtps::rtps::GUID_t target_;
    std::mutex mutex_;
    std::condition_variable changed_;
    bool found_ = false;
};

TEST_F(DdsTest, DiscoveredLocatorsAreLoopbackOrShm) {
    const auto domain = claim_domain(101);
    Participant announced(domain, "pf-test-announced");

    auto* factory = fdds::DomainParticipantFactory::get_instance();
    fdds::DomainParticipantQos qos;
    ASSERT_EQ(factory->get_participant_qos_from_profile(kDefaultParticipantProfile, qos),
              eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
    DiscoveryRecorder recorder(announced.native()->guid());
    fdds::DomainParticipant* observer = factory->create_participant(domain, qos, &recorder);
    ASSERT_NE(observer, nullptr);
    const bool found = recorder.wait();
    factory->delete_participant(observer);
    ASSERT_TRUE(found) << "second participant never discovered the first";

    EXPECT_TRUE(recorder.metatraffic_.multicast.empty());
    EXPECT_TRUE(recorder.default_.multicast.empty());
    ASSERT_FALSE(recorder.metatraffic_.unicast.empty());
    ASSERT_FALSE(recorder.default_.unicast.empty());
    for (const auto& locator : locator_strings(recorder.metatraffic_)) {
        EXPECT_TRUE(is_loopback_or_shm(locator)) << "metatraffic " << locator;
    }
    for (const auto& locator : locator_strings(recorder.default_)) {
        EXPECT_TRUE(is_loopback_or_shm(locator)) << "default " << locator;
    }
}

TEST(LocatorStrings, NamesKindAddressAndPort) {
    eprosima::fastrtps::rtps::Locator_t udp(LOCATOR_KIND_UDPv4, 7412);
    eprosima::fastrtps::rtps::IPLocator::setIPv4(udp, 127, 0, 0, 1);
    EXPECT_EQ(locator_to_string(udp), "UDPv4:127.0.0.1:7412");
    eprosima::fastrtps::rtps::Locator_t multicast(LOCATOR_KIND_UDPv4, 7400);
    eprosima::fastrtps::rtps::IPLocator::setIPv4(multicast, 239, 255, 0, 1);
    EXPECT_FALSE(is_loopback_or_shm(locator_to_string(multicast)));
    EXPECT_EQ(locator_to_string(eprosima::fastrtps::rtps::Locator_t(LOCATOR_KIND_SHM, 7413)), "SHM:7413");
}

}  // namespace
}  // namespace pf::dds::test
