#pragma once
// Lookahead, as conservative parallel simulation uses it: a lockstep source says the earliest
// simulated time at which it may publish again, so steps before it need no sensing round.
// Saying too early only costs a round; saying too late would break determinism.
#include <cstdint>
#include <optional>

namespace pf::lockstep {

// The source cannot tell: every step is a possible sample (the IDL's LOOKAHEAD_ANY_STEP).
inline constexpr uint64_t kAnyStep = 0;
// The source has nothing more to publish in this run.
inline constexpr uint64_t kNever = UINT64_MAX;

// The first time after `after_ns` on the grid offset_ns + m * period_ns (m = 0, 1, ...): the next
// frame of a periodic sensor. A zero period means every instant (kAnyStep).
uint64_t next_on_grid(uint64_t after_ns, uint64_t period_ns, uint64_t offset_ns);

// The earlier of two lookaheads; an absent one does not bound.
uint64_t earliest(uint64_t a, std::optional<uint64_t> b);

}  // namespace pf::lockstep
