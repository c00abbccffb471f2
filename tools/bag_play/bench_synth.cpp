// pf-bag-bench-synth OUT.mcap [--seconds S]: a recording with the rates of a real-time flight
// (500 Hz imu, truth, command; 100 Hz pose, status) for tools/bench-play, until pf-logger writes
// recording.mcap itself.
#include <cmath>
#include <cstdio>

#include <CLI/CLI.hpp>

#include "dds/topics.hpp"
#include "logger/topic_codec.hpp"
#include "mcap/writer.hpp"
#include "passiflightPubSubTypes.h"

namespace {

template <class PubSubType>
struct Channel {
    pf::logger::TypedCodec<PubSubType> codec;
    std::uint16_t id = 0;
    std::uint32_t sequence = 0;
    Channel(pf::mcap::Writer& writer, const char* topic) : codec(topic) {
        id = writer.add_channel(writer.add_schema(codec.type_name(), "omgidl", ""), topic, "cdr");
    }
    void write(pf::mcap::Writer& writer, const typename PubSubType::type& message, std::uint64_t log_time) {
        const auto bytes = codec.serialize_cdr(&message);
        writer.write(id, sequence++, log_time, log_time, reinterpret_cast<const std::byte*>(bytes.data()), bytes.size());
    }
};

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"pf-bag-bench-synth: synthetic real-time flight recording for tools/bench-play"};
    std::string out;
    double seconds = 10.0;
    app.add_option("out", out, "MCAP file to write")->required();
    app.add_option("--seconds", seconds, "Log time to cover [s]")->check(CLI::PositiveNumber);
    CLI11_PARSE(app, argc, argv);

    pf::mcap::Writer writer;
    writer.open(out);
    Channel<pf::msg::ImuStatePubSubType> imu(writer, pf::dds::kImu);
    Channel<pf::msg::SimTruthPubSubType> truth(writer, pf::dds::kSimTruth);
    Channel<pf::msg::ActuatorCommandPubSubType> command(writer, pf::dds::kCommand);
    Channel<pf::msg::MocapPosePubSubType> pose(writer, pf::dds::kMocapPose);
    Channel<pf::msg::ControllerStatusPubSubType> status(writer, pf::dds::kControllerStatus);
    const std::uint64_t start = 1'700'000'000'000'000'000ull;
    const auto steps = static_cast<std::uint64_t>(seconds * 500.0);
    for (std::uint64_t k = 0; k < steps; ++k) {
        const std::uint64_t t = k * 2'000'000;  // 500 Hz
        const double phase = 1e-9 * t;
        pf::msg::SimTruth st;
        st.vehicle_id(1);
        st.stamp_ns(t);
        st.step(k);
        st.position({std::sin(phase), std::cos(phase), 1.0});
        st.orientation({1.0, 0.0, 0.0, 0.0});
        truth.write(writer, st, start + t);
        pf::msg::ImuState i;
        i.vehicle_id(1);
        i.stamp_ns(t);
        i.seq(k);
        i.orientation({1.0, 0.0, 0.0, 0.0});
        imu.write(writer, i, start + t + 20'000);
        pf::msg::ActuatorCommand c;
        c.vehicle_id(1);
        c.stamp_ns(t);
        c.state_stamp_ns(t);
        c.seq(k);
        c.thrust(4.9);
        command.write(writer, c, start + t + 60'000);
        if (k % 5 == 0) {
            pf::msg::MocapPose p;
            p.vehicle_id(1);
            p.stamp_ns(t);
            p.frame_number(k / 5);
            p.tracking_valid(true);
            p.position(st.position());
            p.orientation({1.0, 0.0, 0.0, 0.0});
            pose.write(writer, p, start + t + 30'000);
            pf::msg::ControllerStatus s;
            s.vehicle_id(1);
            s.stamp_ns(t);
            s.mode(pf::msg::MODE_FLYING);
            status.write(writer, s, start + t + 70'000);
        }
    }
    writer.close();
    std::printf("%s: %.1f s, %llu steps\n", out.c_str(), seconds, static_cast<unsigned long long>(steps));
    return 0;
}
