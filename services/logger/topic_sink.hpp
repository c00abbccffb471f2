#pragma once
// Where recorded samples go. The recorder owns one sink per (topic, output format) and calls it
// under that topic's lock, so a sink needs no locking of its own for per-topic state (a sink that
// shares one file between topics, like an MCAP writer, must lock that file itself).
#include <cstdint>
#include <functional>
#include <memory>

#include "logger/topic_codec.hpp"

namespace pf::logger {

struct RecordedSample {
    const void* message;       // points to codec.topic()'s message type
    std::uint64_t receive_ns;  // CLOCK_REALTIME when the logger got it (CSV ignores it)
    std::uint64_t index;       // 0-based arrival index within the topic
    std::uint64_t source_ns = 0;  // DDS source timestamp (writer's CLOCK_REALTIME), 0 if unknown
};

class TopicSink {
public:
    virtual ~TopicSink() = default;
    // Called for every sample of the topic, in arrival order. Throws on an I/O failure.
    virtual void write(const RecordedSample& sample) = 0;
    // Pushes buffered data to the OS. Throws on an I/O failure.
    virtual void flush() = 0;
    // Makes every sample written so far readable by another process (the END handshake calls
    // it before acknowledging). A sink that buffers beyond flush() (an MCAP chunk) overrides it.
    virtual void commit() { flush(); }
};

// Makes the sink of one topic; called once per recorded topic when the recorder starts, so a
// file that cannot be opened fails the start-up, not the first sample.
using SinkFactory = std::function<std::unique_ptr<TopicSink>(const TopicCodec& codec)>;

}  // namespace pf::logger
