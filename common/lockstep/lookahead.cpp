#include "lockstep/lookahead.hpp"

#include <algorithm>

namespace pf::lockstep {

uint64_t next_on_grid(uint64_t after_ns, uint64_t period_ns, uint64_t offset_ns) {
  if (period_ns == 0) return kAnyStep;
  if (after_ns < offset_ns) return offset_ns;
  const uint64_t frames = (after_ns - offset_ns) / period_ns + 1;
  if (frames > (kNever - offset_ns) / period_ns) return kNever;
  return offset_ns + frames * period_ns;
}

uint64_t earliest(uint64_t a, std::optional<uint64_t> b) { return b ? std::min(a, *b) : a; }

}  // namespace pf::lockstep
