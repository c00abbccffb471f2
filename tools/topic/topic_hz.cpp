#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <mutex>

#include "dds/participant.hpp"
#include "dds/stop_signal.hpp"
#include "dds/topic_types.hpp"
#include "topic/topic_commands.hpp"

namespace pf::topic {

namespace {

// Arrival times on the steady clock; the statistics are over the intervals between them.
class ArrivalWindow {
public:
    explicit ArrivalWindow(std::size_t window) : window_(window < 1 ? 1 : window) {}
    void arrived() {
        std::lock_guard<std::mutex> lock(mutex_);
        times_.push_back(std::chrono::steady_clock::now());
        while (times_.size() > window_ + 1) times_.pop_front();
        ++total_;
    }
    // TRANSIENT_LOCAL topics deliver their history in one burst on joining; dropping what came
    // before the first tick keeps that burst out of the rate.
    void forget() {
        std::lock_guard<std::mutex> lock(mutex_);
        times_.clear();
        reported_total_ = total_;
    }
    // One report in `ros2 topic hz` shape, or "no new messages" when nothing arrived since the last.
    std::string report() {
        std::lock_guard<std::mutex> lock(mutex_);
        if (total_ == reported_total_) return "no new messages\n";
        reported_total_ = total_;
        if (times_.size() < 2) return "";
        std::vector<double> intervals;
        for (std::size_t i = 1; i < times_.size(); ++i) {
            intervals.push_back(std::chrono::duration<double>(times_[i] - times_[i - 1]).count());
        }
        double sum = 0.0, min = intervals.front(), max = intervals.front();
        for (double d : intervals) {
            sum += d;
            min = std::min(min, d);
            max = std::max(max, d);
        }
        const double mean = sum / intervals.size();
        double var = 0.0;
        for (double d : intervals) var += (d - mean) * (d - mean);
        const double std_dev = std::sqrt(var / intervals.size());
        char text[256];
        std::snprintf(text, sizeof text, "average rate: %.3f\n\tmin: %.3fs max: %.3fs std dev: %.5fs window: %zu\n",
                      mean > 0.0 ? 1.0 / mean : 0.0, min, max, std_dev, intervals.size() + 1);
        return text;
    }

private:
    std::size_t window_;
    std::mutex mutex_;
    std::deque<std::chrono::steady_clock::time_point> times_;
    std::uint64_t total_ = 0;
    std::uint64_t reported_total_ = 0;
};

}  // namespace

int run_hz(const HzOptions& options) {
    require_known_topic(options.topic);
    ArrivalWindow window(options.window);
    pf::dds::Participant participant(options.domain, "pf-topic");
    pf::dds::visit_topic_type(options.topic, [&](auto tag) {
        using PubSubType = typename decltype(tag)::type;
        participant.make_reader<PubSubType>(
            options.topic, [&window](const typename PubSubType::type&) { window.arrived(); }, kMonitorQos);
    });
    std::uint64_t reports = 0;
    if (pf::dds::StopSignal::wait_for(std::chrono::seconds(1))) return 0;
    window.forget();
    while (!options.count || reports < *options.count) {
        if (pf::dds::StopSignal::wait_for(std::chrono::seconds(1))) break;
        const std::string text = window.report();
        if (text.empty()) continue;
        std::fputs(text.c_str(), stdout);
        std::fflush(stdout);
        if (text.rfind("average rate", 0) == 0) ++reports;
    }
    participant.close();
    return 0;
}

}  // namespace pf::topic
