#include "lockstep/ack_ledger.hpp"

#include <algorithm>

namespace pf::lockstep {

void AckLedger::record(const std::string& node, const Answer& answer) {
  auto [it, first] = answers_.try_emplace(node, answer);
  if (!first && answer.step >= it->second.step) it->second = answer;
}

bool AckLedger::sense_due(const std::vector<std::string>& sensors, uint64_t stamp_ns) const {
  return !due(sensors, stamp_ns).empty();
}

std::vector<std::string> AckLedger::due(const std::vector<std::string>& sensors, uint64_t stamp_ns) const {
  std::vector<std::string> out;
  for (const auto& s : sensors) {
    auto it = answers_.find(s);
    if (it == answers_.end() || it->second.next_publish_ns <= stamp_ns) out.push_back(s);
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
  return it != answers_.end() && it->second.volunteers && it->second.step < step &&
         it->second.next_publish_ns <= stamp_ns;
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
  return it != answers_.end() && it->second.volunteers;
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
    if (it == answers_.end() || !it->second.volunteers) continue;
    const Answer& last = it->second;
    c = count(c.name);
    if (!volunteer_awaited(c.name, step, stamp_ns)) continue;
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
  return it != answers_.end() && it->second.step >= step;
}

uint64_t AckLedger::published(const std::string& node) const {
  auto it = answers_.find(node);
  return it == answers_.end() ? 0 : it->second.published;
}

SensorCount AckLedger::count(const std::string& sensor) const {
  auto it = answers_.find(sensor);
  if (it == answers_.end()) return {sensor, "", 0};
  return {sensor, it->second.topic, it->second.published};
}

std::vector<SensorCount> AckLedger::counts(const std::vector<std::string>& sensors) const {
  std::vector<SensorCount> out;
  out.reserve(sensors.size());
  for (const auto& s : sensors) out.push_back(count(s));
  return out;
}

}  // namespace pf::lockstep
