#include "lockstep/recording_progress.hpp"

namespace pf::lockstep {

void StepNeeds::need(std::size_t slot, uint64_t want) {
  for (std::size_t i = 0; i < count; ++i) {
    if (needs[i].slot == slot) {
      needs[i].want += want;
      return;
    }
  }
  if (count < needs.size()) needs[count++] = {slot, want};
}

void RecordingProgress::queue(const StepNeeds& needs) {
  if (last_queued_ && needs.step <= *last_queued_) return;
  last_queued_ = needs.step;
  unrecorded_.push_back(needs);
}

}  // namespace pf::lockstep
