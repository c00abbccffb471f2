#pragma once
// A gamepad behind one small interface, so a set-point source can be tested with a fake and the
// Linux joystick API could be swapped for evdev without touching its users.
#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "joystick/js_event.hpp"

namespace pf::joystick {

enum class ReadResult { Events, Timeout, Lost };

class InputDevice {
 public:
  virtual ~InputDevice() = default;
  virtual bool open(
      std::string* why) = 0;  // false with a reason (path, errno text) if it cannot be opened now
  virtual bool is_open() const = 0;
  // Waits up to timeout for records; appends complete decoded events to `out` (a record that does
  // not decode is counted in rejected()); Lost (device closed) on EOF (a FIFO whose writer
  // closed), ENODEV or any error other than EAGAIN/EINTR. A partial record is kept until its
  // remaining bytes arrive. Events read before the loss in the same call are returned as Events
  // (the device is closed already, is_open() is false); the next call then says Lost. A closed
  // device reads Lost at once.
  virtual ReadResult read(std::vector<JsEvent>& out, std::chrono::milliseconds timeout) = 0;
  virtual void close() = 0;
  virtual std::string name() const = 0;   // path, and the device's JSIOCGNAME when it has one
  virtual uint64_t rejected() const = 0;  // records that did not decode, over the object's life
};

// The Linux joystick API (/dev/input/jsN). A FIFO carrying the same 8-byte records stands in for
// it in tests: it opens without a writer, reads Timeout until one connects, and Lost once that
// writer closes (reopen to wait for the next writer).
// path "auto": the first /dev/input/js0..js31 that opens (searched again on every open()).
class JsDevice final : public InputDevice {
 public:
  explicit JsDevice(std::string path);
  ~JsDevice() override;
  JsDevice(const JsDevice&) = delete;
  JsDevice& operator=(const JsDevice&) = delete;

  bool open(std::string* why) override;
  bool is_open() const override { return fd_ >= 0; }
  ReadResult read(std::vector<JsEvent>& out, std::chrono::milliseconds timeout) override;
  void close() override;
  std::string name() const override;
  uint64_t rejected() const override { return rejected_; }

  // The path of the last successful open (kept after a loss, so it can be named); "" before one.
  const std::string& opened_path() const { return opened_path_; }

 private:
  bool open_path(const std::string& path, std::string* why, int* err);
  // Reads what is there now; false when the device is gone (and then closed).
  bool drain(std::vector<JsEvent>& out);

  std::string path_;
  std::string opened_path_;
  std::string device_name_;  // JSIOCGNAME, "" for a FIFO
  int fd_ = -1;
  std::vector<uint8_t> pending_;  // bytes of a record not complete yet
  uint64_t rejected_ = 0;
};

}  // namespace pf::joystick
