#pragma once
// The clock master's record of its lockstep peers' answers: which step each one answered last,
// how many samples it had published then and on which topic, and when it may publish next. No DDS: the plant
// and its tests feed it.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "lockstep/sensor_counts.hpp"

namespace pf::lockstep {

class AckLedger {
 public:
  struct Answer {
    uint64_t step = 0;
    uint64_t published = 0;
    uint64_t next_publish_ns = 0;
    std::string topic;        // a sensor's: what it publishes on
    bool volunteers = false;  // acks the steps its lookahead names unasked
    // A volunteer's promise (the IDL's LockstepAck): exactly one sample at each of its next
    // promised_frames frames, the first at next_publish_ns, each next one at the first step at
    // or after the first multiple of frame_period_ns past the step before; acked again at the
    // last. 0: none.
    uint32_t promised_frames = 0;
    uint64_t frame_period_ns = 0;
  };

  // Keeps the newest step's answer; a re-sent older one changes nothing.
  void record(const std::string& node, const Answer& answer);

  // The step about to be judged: a promising volunteer's frames are counted here, so every
  // consumer of a promise enters each step once, in order, before asking about it (again is
  // harmless). A promise whose steps were not all entered is lost: that volunteer is awaited
  // until it acks anew.
  void enter_step(uint64_t step, uint64_t stamp_ns);
  // Whether a listed volunteer's promise has a frame at the entered step: its sample is coming
  // although no ack is awaited (a plant sends such a step's truth where a mocap reads it).
  bool any_promised_frame(const std::vector<std::string>& sensors) const;
  // Those volunteers, comma-separated ("" when none): for a stalled step's message.
  std::string promised_frame_of(const std::vector<std::string>& sensors) const;

  // The listed sensors that may publish at stamp_ns (or never answered), by their lookahead alone:
  // a promise is not consulted, since only volunteers promise and none of them is asked.
  std::vector<std::string> due(const std::vector<std::string>& sensors, uint64_t stamp_ns) const;
  // Those of them that wait to be asked: every due one but the volunteers.
  std::vector<std::string> to_ask(const std::vector<std::string>& sensors, uint64_t stamp_ns) const;
  // The listed volunteers that may publish at stamp_ns and have not acked `step` yet,
  // comma-separated ("" when none). A copy of the answers that is behind only names more.
  std::string awaited_volunteers(const std::vector<std::string>& sensors, uint64_t step,
                                 uint64_t stamp_ns) const;
  // The same as a test, without building the list: for the loop's path.
  bool any_volunteer_awaited(const std::vector<std::string>& sensors, uint64_t step, uint64_t stamp_ns) const;
  bool volunteers(const std::string& node) const;
  // `counts` with each volunteer's entry taken from its answers:
  // its ack of `step` where it may publish at stamp_ns, else its last (nothing since). Empty while
  // a volunteer's ack of `step` is still to come.
  std::optional<std::vector<SensorCount>> with_volunteers(std::vector<SensorCount> counts,
                                                          const std::vector<std::string>& sensors,
                                                          uint64_t step, uint64_t stamp_ns) const;
  // Before a volunteer's ack of `step` is in: the counts as they are if each awaited volunteer
  // published one sample at it. Holding that many proves it did, since nothing is published
  // past the step in flight, so a consumer may answer on the sample and not wait for its ack.
  // Only for volunteers that publish at most one sample per step, on `one_per_step_topic` (a
  // mocap: one pose per frame), and only where `step` is the first they may publish at since
  // their last ack (their lookahead lies after `previous_stamp_ns`, the step before's stamp);
  // nullopt otherwise. A copy of the answers that is behind bounds nothing and gives nullopt.
  std::optional<std::vector<SensorCount>> with_volunteers_publishing(
      std::vector<SensorCount> counts, const std::vector<std::string>& sensors, uint64_t step,
      uint64_t stamp_ns, uint64_t previous_stamp_ns, const std::string& one_per_step_topic) const;
  // The listed nodes that have not answered `step` yet, comma-separated ("" when all have).
  std::string silent(const std::vector<std::string>& nodes, uint64_t step) const;
  bool answered(const std::string& node, uint64_t step) const;
  // Samples the node had published at its last answer (0 before any).
  uint64_t published(const std::string& node) const;
  // A sensor's count (topic "" and 0 if it never answered): its last answer's, plus the frames
  // its promise has had since, through the entered step. The listed sensors' in list order.
  SensorCount count(const std::string& sensor) const;
  std::vector<SensorCount> counts(const std::vector<std::string>& sensors) const;

 private:
  struct Entry {
    Answer answer;
    uint32_t frames = 0;   // promised frames since the answer, through step `through`
    uint64_t through = 0;  // the last step the frames are counted for
    uint64_t next_frame_ns = 0;
    bool framed_at_through = false;
    bool lost = false;  // a step between went unentered: the count is unknown
    bool promising() const {
      return answer.volunteers && answer.promised_frames > 0 && answer.frame_period_ns > 0;
    }
  };
  static void count_step(Entry& e, uint64_t step, uint64_t stamp_ns);
  bool promised_frame(const std::string& sensor) const;
  bool volunteer_awaited(const std::string& sensor, uint64_t step, uint64_t stamp_ns) const;
  std::map<std::string, Entry, std::less<>> answers_;
  bool entered_ = false;
  uint64_t entered_step_ = 0;
  uint64_t entered_stamp_ = 0;
};

}  // namespace pf::lockstep
