#pragma once
// A gamepad on the writing end of a FIFO: the kernel's js_event records (8 bytes: u32 time [ms],
// s16 value, u8 type, u8 number, little-endian; type 1 button, 2 axis, 0x80 ORed into the state
// sent on open), written from the kernel's description, independently of the reader in common/.
#include <array>
#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

namespace pf::joystick_emulate {

std::array<uint8_t, 8> encode_js_record(uint32_t time_ms, int16_t value, uint8_t type, uint8_t number);

class FifoGamepad {
 public:
  FifoGamepad(std::string path, int axes, int buttons);
  ~FifoGamepad();
  FifoGamepad(const FifoGamepad&) = delete;
  FifoGamepad& operator=(const FifoGamepad&) = delete;

  // Creates the FIFO if it does not exist; throws std::runtime_error if the path is something else.
  void create();
  // Opens the writing end once a reader has it open (waits up to `timeout`), then sends the state
  // as INIT records, as the kernel does on open. Throws std::runtime_error on timeout or error.
  void connect(std::chrono::milliseconds timeout);
  void disconnect();
  bool connected() const { return fd_ >= 0; }
  // Sets the state; sent at once while connected. False if the reader went away (then disconnected).
  bool set_axis(uint8_t number, int16_t value);
  bool set_button(uint8_t number, bool pressed);

 private:
  bool write_record(int16_t value, uint8_t type, uint8_t number);
  uint32_t now_ms() const;

  std::string path_;
  std::vector<int16_t> axes_;
  std::vector<uint8_t> buttons_;
  int fd_ = -1;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace pf::joystick_emulate
