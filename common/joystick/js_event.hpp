#pragma once
// One record of the Linux joystick API (/dev/input/jsN, include/uapi/linux/joystick.h): what a
// read() of the device returns, 8 bytes in the host's byte order.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>

namespace pf::joystick {

inline constexpr uint8_t kJsTypeButton = 0x01;
inline constexpr uint8_t kJsTypeAxis = 0x02;
// ORed into the synthetic events the driver sends right after open() to report the initial state.
inline constexpr uint8_t kJsTypeInit = 0x80;

struct JsEvent {
  uint32_t time_ms = 0;  // driver timestamp, arbitrary origin
  int16_t value = 0;     // axis -32767..32767, button 0/1
  uint8_t type = 0;
  uint8_t number = 0;  // axis or button index

  bool is_init() const { return (type & kJsTypeInit) != 0; }
  bool is_axis() const { return (type & ~kJsTypeInit) == kJsTypeAxis; }
  bool is_button() const { return (type & ~kJsTypeInit) == kJsTypeButton; }
};

inline constexpr std::size_t kJsEventSize = 8;

// nullopt when (type & ~INIT) is neither axis nor button, or a button value is not 0/1: such a
// record means the stream is not a joystick or has lost its framing.
std::optional<JsEvent> decode_js_event(const uint8_t* bytes);  // reads exactly kJsEventSize bytes
// The inverse, for fake devices in tests and tools.
std::array<uint8_t, kJsEventSize> encode_js_event(const JsEvent& event);

}  // namespace pf::joystick
