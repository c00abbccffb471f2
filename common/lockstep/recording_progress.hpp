#pragma once
// A recorder's part of lockstep, without DDS. Each clock says how many samples of each recorded
// topic its step needs: the plant's own counts and, per sensor topic, the sum over that topic's
// sensors. A step is recorded once every need is met, and the recorder acks "recorded through
// step s" no more often than every `ack_every` steps, so that the plant can keep within a window
// of it without a round trip per step.
#include <array>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>

namespace pf::lockstep {

// What one step needs, per slot (the recorder's own numbering of its topics). Fixed size: one is
// queued per progress clock, and a step names at most the plant's four topics and eight sensors.
struct StepNeeds {
  struct Need {
    std::size_t slot = 0;
    uint64_t want = 0;
  };
  static constexpr std::size_t kMaxNeeds = 4 + 8;

  uint64_t step = 0;
  std::array<Need, kMaxNeeds> needs{};
  std::size_t count = 0;

  // Adds `want` to the slot's need: a second sensor of a topic adds to the first one's count.
  // Beyond kMaxNeeds distinct slots a need is dropped, which can only make the ack early for that
  // topic; the IDL's bounds keep a clock within it.
  void need(std::size_t slot, uint64_t want);

  // Whether have(slot) meets every need.
  template <class Have>
  bool met(Have&& have) const {
    for (std::size_t i = 0; i < count; ++i) {
      if (have(needs[i].slot) < needs[i].want) return false;
    }
    return true;
  }
};

class RecordingProgress {
 public:
  explicit RecordingProgress(uint64_t ack_every) : ack_every_(ack_every) {}

  // Queues a step's needs; a step at or before the last queued one (a re-sent clock) is ignored.
  void queue(const StepNeeds& needs);

  // Drops every queued step that have(slot) now meets, oldest first; returns the step to ack, if
  // the recorded-through step moved ack_every or more past the last ack (or there was none).
  template <class Have>
  std::optional<uint64_t> advance(Have&& have) {
    std::optional<uint64_t> through;
    while (!unrecorded_.empty() && unrecorded_.front().met(have)) {
      through = unrecorded_.front().step;
      unrecorded_.pop_front();
    }
    if (!through || (last_ack_ && *through < *last_ack_ + ack_every_)) return std::nullopt;
    last_ack_ = through;
    return through;
  }

  // Whether a queued step waits for samples.
  bool pending() const { return !unrecorded_.empty(); }

 private:
  uint64_t ack_every_;
  std::deque<StepNeeds> unrecorded_;
  std::optional<uint64_t> last_queued_;
  std::optional<uint64_t> last_ack_;
};

}  // namespace pf::lockstep
