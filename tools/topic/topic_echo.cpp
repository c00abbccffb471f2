#include <condition_variable>
#include <cstdio>
#include <deque>
#include <mutex>
#include <stdexcept>

#include "dds/participant.hpp"
#include "dds/stop_signal.hpp"
#include "dds/topic_types.hpp"
#include "logger/topic_codec.hpp"
#include "topic/message_text.hpp"
#include "topic/topic_commands.hpp"

namespace pf::topic {

void require_known_topic(const std::string& topic) {
    if (!pf::dds::visit_topic_type(topic, [](auto) {})) {
        throw std::runtime_error("unknown topic '" + topic + "' (known: " + pf::dds::known_topics_list() + ")");
    }
}

namespace {

// Formatting happens on the DDS thread, printing on the main one, so stdout is never written
// from two threads and the process can stop after exactly `count` samples.
class Lines {
public:
    void push(std::string text) {
        {
            std::lock_guard<std::mutex> lock(mutex_);
            queue_.push_back(std::move(text));
        }
        cv_.notify_all();
    }
    bool pop(std::string& text) {
        pf::dds::StopSignal::WakeGuard wake([this] {
            std::lock_guard<std::mutex> lock(mutex_);
            cv_.notify_all();
        });
        std::unique_lock<std::mutex> lock(mutex_);
        cv_.wait(lock, [&] { return !queue_.empty() || pf::dds::StopSignal::requested(); });
        if (queue_.empty()) return false;
        text = std::move(queue_.front());
        queue_.pop_front();
        return true;
    }

private:
    std::mutex mutex_;
    std::condition_variable cv_;
    std::deque<std::string> queue_;
};

}  // namespace

int run_echo(const EchoOptions& options) {
    require_known_topic(options.topic);
    Lines lines;
    pf::dds::Participant participant(options.domain, "pf-topic");
    pf::dds::visit_topic_type(options.topic, [&](auto tag) {
        using PubSubType = typename decltype(tag)::type;
        using Message = typename PubSubType::type;
        if (options.csv) {
            auto codec = std::make_shared<pf::logger::TypedCodec<PubSubType>>(options.topic);
            std::string header;
            for (const auto& column : codec->csv_columns()) header += (header.empty() ? "" : ",") + column;
            std::printf("%s\n", header.c_str());
            std::fflush(stdout);
            participant.make_reader<PubSubType>(
                options.topic,
                [codec, &lines](const Message& m) {
                    std::string row;
                    codec->append_csv_row(&m, row);
                    lines.push(row + "\n");
                },
                kMonitorQos);
        } else {
            participant.make_reader<PubSubType>(
                options.topic, [&lines](const Message& m) { lines.push(message_text(m) + "---\n"); }, kMonitorQos);
        }
    });
    std::uint64_t printed = 0;
    std::string text;
    while ((!options.count || printed < *options.count) && lines.pop(text)) {
        std::fputs(text.c_str(), stdout);
        std::fflush(stdout);
        ++printed;
    }
    participant.close();  // no callback may touch `lines` after this
    return 0;
}

}  // namespace pf::topic
