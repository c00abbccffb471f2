#include "joystick/js_event.hpp"

#include <bit>

namespace pf::joystick {

// The kernel writes the struct in host order; decoding little-endian explicitly keeps the byte
// layout the tests build by hand identical to a device's, which holds only on little-endian hosts.
static_assert(std::endian::native == std::endian::little, "js_event records are decoded as little-endian");

std::optional<JsEvent> decode_js_event(const uint8_t* bytes) {
  JsEvent e;
  e.time_ms = static_cast<uint32_t>(bytes[0]) | static_cast<uint32_t>(bytes[1]) << 8 |
              static_cast<uint32_t>(bytes[2]) << 16 | static_cast<uint32_t>(bytes[3]) << 24;
  e.value = static_cast<int16_t>(static_cast<uint16_t>(bytes[4] | bytes[5] << 8));
  e.type = bytes[6];
  e.number = bytes[7];
  if (!e.is_axis() && !e.is_button()) return std::nullopt;
  if (e.is_button() && e.value != 0 && e.value != 1) return std::nullopt;
  return e;
}

std::array<uint8_t, kJsEventSize> encode_js_event(const JsEvent& event) {
  const auto value = static_cast<uint16_t>(event.value);
  return {static_cast<uint8_t>(event.time_ms),
          static_cast<uint8_t>(event.time_ms >> 8),
          static_cast<uint8_t>(event.time_ms >> 16),
          static_cast<uint8_t>(event.time_ms >> 24),
          static_cast<uint8_t>(value),
          static_cast<uint8_t>(value >> 8),
          event.type,
          event.number};
}

}  // namespace pf::joystick
