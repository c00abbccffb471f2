#pragma once
// Which set-point the controller follows when several sources publish one (a mission and a
// joystick): the fresh claim of highest priority. A change of owner never jumps the set-point: it
// slews from the one in force to the new owner's at a bounded speed, faster than the new owner
// moves by the handover speed, so it always catches up. No DDS, no clock: tests drive it.
#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include "control/pbc_controller.hpp"

namespace pf::controller {

struct HandoverLimits {
  double speed_mps = 1.0;       // on top of the new owner's own speed
  double yaw_rate_rad_s = 1.0;  // on top of the new owner's yaw rate (not known: 0)
};

class SetpointMux {
 public:
  // `freshness_ns`: a claim older than this no longer competes (the controller's set-point timeout).
  SetpointMux(HandoverLimits limits, uint64_t freshness_ns);

  // A valid set-point (the caller has refused invalid ones). `released`: the source gives up its claim.
  void offer(const std::string& source, uint8_t priority, bool released, const control::Reference& reference,
             uint64_t now_ns);
  // Picks the owner at now_ns and advances the hand-over slew; the set-point in force, or nothing
  // before the first claim. With one source it is that source's set-point, bit for bit.
  std::optional<control::Reference> update(uint64_t now_ns);

  // Bumped each time update()'s result or the owner's sample changes, so the caller forwards only news.
  uint64_t version() const { return version_; }
  const std::string& owner() const { return owner_; }  // "" before the first claim (or a source named "")
  bool has_owner() const { return has_owner_; }
  // When the owner's newest sample arrived: its freshness, not the slew's.
  uint64_t owner_received_ns() const;
  bool in_handover() const { return handover_; }
  uint64_t handovers() const { return handovers_; }

 private:
  struct Claim {
    uint8_t priority = 0;
    bool released = false;
    control::Reference reference;
    uint64_t received_ns = 0;
  };
  // The owner at now_ns (a key of claims_, or owner_), nullptr before any claim: a pointer, since
  // a copy of the name would allocate per pose for a name past the small-string buffer.
  const std::string* choose_owner(uint64_t now_ns) const;
  void slew(const control::Reference& target, double dt);

  HandoverLimits limits_;
  uint64_t freshness_ns_;
  std::map<std::string, Claim> claims_;
  std::string owner_;
  bool has_owner_ = false;
  std::optional<control::Reference> output_;
  std::optional<uint64_t> last_update_ns_;
  bool handover_ = false;
  uint64_t version_ = 0;
  uint64_t handovers_ = 0;
};

}  // namespace pf::controller
