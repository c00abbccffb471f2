#include "lockstep/ack_ledger.hpp"

#include <algorithm>

#include "lockstep/lookahead.hpp"

namespace pf::lockstep {

void AckLedger::record(const std::string& node, const Answer& answer) {
  auto [it, first] = answers_.try_emplace(node);
  Entry& e = it->second;
  if (!first && (answer.step < e.answer.step || (answer.step == e.answer.step && e.promising()))) return;
  e = Entry{};
  e.answer = answer;
  e.through = answer.step;
  e.next_frame_ns = answer.next_publish_ns;
  // The ack of a promise's last frame can trail the step after it: a controller answers that
  // frame on its sample, and the plant's next IMU sample may come first. That one step's stamp
  // is known; more cannot be outstanding, since the plant waits for this ack.
  if (e.promising() && entered_ && entered_step_ > answer.step) count_step(e, entered_step_, entered_stamp_);
}

void AckLedger::count_step(Entry& e, uint64_t step, uint64_t stamp_ns) {
  if (!e.promising() || step <= e.through) return;
  if (step != e.through + 1) {
    e.lost = true;
    e.through = step;
    e.framed_at_through = false;
    return;
  }
  e.through = step;
  e.framed_at_through = !e.lost && e.frames < e.answer.promised_frames && stamp_ns >= e.next_frame_ns;
  if (e.framed_at_through) {
    ++e.frames;
    e.next_frame_ns = next_on_grid(stamp_ns, e.answer.frame_period_ns, 0);
  }
}

void AckLedger::enter_step(uint64_t step, uint64_t stamp_ns) {
  if (entered_ && step <= entered_step_) return;
  entered_ = true;
  entered_step_ = step;
  entered_stamp_ = stamp_ns;
  for (auto& [node, e] : answers_) count_step(e, step, stamp_ns);
}

bool AckLedger::promised_frame(const std::string& sensor) const {
  auto it = answers_.find(sensor);
  if (!entered_ || it == answers_.end()) return false;
  const Entry& e = it->second;
  return e.promising() && !e.lost && e.answer.step < entered_step_ && e.through == entered_step_ &&
         e.framed_at_through;
}

bool AckLedger::any_promised_frame(const std::vector<std::string>& sensors) const {
  return std::any_of(sensors.begin(), sensors.end(), [&](const std::string& s) { return promised_frame(s); });
}

std::string AckLedger::promised_frame_of(const std::vector<std::string>& sensors) const {
  std::string list;
  for (const auto& s : sensors) {
    if (promised_frame(s)) list += (list.empty() ? "" : ", ") + s;
  }
  return list;
}

std::vector<std::string> AckLedger::due(const std::vector<std::string>& sensors, uint64_t stamp_ns) const {
  std::vector<std::string> out;
  for (const auto& s : sensors) {
    auto it = answers_.find(s);
    if (it == answers_.end()) {
      out.push_back(s);
      continue;
    }
    if (it->second.answer.next_publish_ns <= stamp_ns) out.push_back(s);
  }
  return out;
}

std::vector<std::string> AckLedger::to_ask(const std::vector<std::string>& sensors, uint64_t stamp_ns) const {
  std::vector<std::string> out = due(sensors, stamp_ns);
  std::erase_if(out, [this](const std::string& s) { return volunteers(s); });
  return out;
}

bool AckLedger::volunteer_awaited(const std::string& sensor, uint64_t step, uint64_t stamp_ns) const {
  auto it = answers_.find(sensor);
  if (it == answers_.end() || !it->second.answer.volunteers || it->second.answer.step >= step) return false;
  const Entry& e = it->second;
  if (!e.promising()) return e.answer.next_publish_ns <= stamp_ns;
  // Its ack is due at the promise's last frame, and nothing is known past it.
  if (e.lost || e.frames >= e.answer.promised_frames) return true;
  return e.through < step && e.next_frame_ns <= stamp_ns;  // a step not entered: as if unpromised
}

bool AckLedger::any_volunteer_awaited(const std::vector<std::string>& sensors, uint64_t step,
                                      uint64_t stamp_ns) const {
  return std::any_of(sensors.begin(), sensors.end(),
                     [&](const std::string& s) { return volunteer_awaited(s, step, stamp_ns); });
}

std::string AckLedger::awaited_volunteers(const std::vector<std::string>& sensors, uint64_t step,
                                          uint64_t stamp_ns) const {
  std::string list;
  for (const auto& s : sensors) {
    if (volunteer_awaited(s, step, stamp_ns)) list += (list.empty() ? "" : ", ") + s;
  }
  return list;
}

bool AckLedger::volunteers(const std::string& node) const {
  auto it = answers_.find(node);
  return it != answers_.end() && it->second.answer.volunteers;
}

std::optional<std::vector<SensorCount>> AckLedger::with_volunteers(std::vector<SensorCount> counts,
                                                                   const std::vector<std::string>& sensors,
                                                                   uint64_t step, uint64_t stamp_ns) const {
  if (any_volunteer_awaited(sensors, step, stamp_ns)) return std::nullopt;
  for (auto& c : counts) {
    if (volunteers(c.name)) c = count(c.name);
  }
  return counts;
}

std::optional<std::vector<SensorCount>> AckLedger::with_volunteers_publishing(
    std::vector<SensorCount> counts, const std::vector<std::string>& sensors, uint64_t step,
    uint64_t stamp_ns, uint64_t previous_stamp_ns, const std::string& one_per_step_topic) const {
  if (previous_stamp_ns >= stamp_ns) return std::nullopt;
  for (auto& c : counts) {
    auto it = answers_.find(c.name);
    if (it == answers_.end() || !it->second.answer.volunteers) continue;
    const Entry& e = it->second;
    const Answer& last = e.answer;
    c = count(c.name);
    if (!volunteer_awaited(c.name, step, stamp_ns)) continue;
    if (e.promising()) {
      // Awaited at its promise's last frame, which the count holds already; past it, unbounded.
      if (e.lost || e.through != step || !e.framed_at_through) return std::nullopt;
      continue;
    }
    // Its last ack promised nothing before next_publish_ns: if that lies after the step before,
    // this step is the one sample it may have published since.
    if (last.topic != one_per_step_topic || last.next_publish_ns <= previous_stamp_ns) return std::nullopt;
    ++c.published;
  }
  // An awaited volunteer the counts do not list cannot be bounded here.
  for (const auto& s : sensors) {
    if (volunteer_awaited(s, step, stamp_ns) &&
        std::none_of(counts.begin(), counts.end(), [&](const SensorCount& c) { return c.name == s; }))
      return std::nullopt;
  }
  return counts;
}

std::string AckLedger::silent(const std::vector<std::string>& nodes, uint64_t step) const {
  std::string list;
  for (const auto& n : nodes) {
    if (!answered(n, step)) list += (list.empty() ? "" : ", ") + n;
  }
  return list;
}

bool AckLedger::answered(const std::string& node, uint64_t step) const {
  auto it = answers_.find(node);
  return it != answers_.end() && it->second.answer.step >= step;
}

uint64_t AckLedger::published(const std::string& node) const {
  auto it = answers_.find(node);
  return it == answers_.end() ? 0 : it->second.answer.published;
}

SensorCount AckLedger::count(const std::string& sensor) const {
  auto it = answers_.find(sensor);
  if (it == answers_.end()) return {sensor, "", 0};
  const Entry& e = it->second;
  return {sensor, e.answer.topic, e.answer.published + (e.promising() ? e.frames : 0)};
}

std::vector<SensorCount> AckLedger::counts(const std::vector<std::string>& sensors) const {
  std::vector<SensorCount> out;
  out.reserve(sensors.size());
  for (const auto& s : sensors) out.push_back(count(s));
  return out;
}

}  // namespace pf::lockstep
