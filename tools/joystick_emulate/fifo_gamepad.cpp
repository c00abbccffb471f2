#include "joystick_emulate/fifo_gamepad.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <thread>

namespace pf::joystick_emulate {

std::array<uint8_t, 8> encode_js_record(uint32_t time_ms, int16_t value, uint8_t type, uint8_t number) {
  const auto v = static_cast<uint16_t>(value);
  return {static_cast<uint8_t>(time_ms & 0xff),
          static_cast<uint8_t>((time_ms >> 8) & 0xff),
          static_cast<uint8_t>((time_ms >> 16) & 0xff),
          static_cast<uint8_t>((time_ms >> 24) & 0xff),
          static_cast<uint8_t>(v & 0xff),
          static_cast<uint8_t>((v >> 8) & 0xff),
          type,
          number};
}

FifoGamepad::FifoGamepad(std::string path, int axes, int buttons)
    : path_(std::move(path)),
      axes_(static_cast<std::size_t>(axes), 0),
      buttons_(static_cast<std::size_t>(buttons), 0) {}

FifoGamepad::~FifoGamepad() { disconnect(); }

void FifoGamepad::create() {
  struct stat st {};
  if (::stat(path_.c_str(), &st) == 0) {
    if (!S_ISFIFO(st.st_mode)) throw std::runtime_error(path_ + ": exists and is not a FIFO");
    return;
  }
  if (::mkfifo(path_.c_str(), 0600) != 0 && errno != EEXIST) {
    throw std::runtime_error(path_ + ": mkfifo: " + std::strerror(errno));
  }
}

uint32_t FifoGamepad::now_ms() const {
  return static_cast<uint32_t>(
      std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - start_)
          .count());
}

void FifoGamepad::connect(std::chrono::milliseconds timeout) {
  if (fd_ >= 0) return;
  const auto end = std::chrono::steady_clock::now() + timeout;
  // O_NONBLOCK: the open fails with ENXIO while nobody reads, instead of blocking for ever.
  while ((fd_ = ::open(path_.c_str(), O_WRONLY | O_NONBLOCK | O_CLOEXEC)) < 0) {
    if (errno != ENXIO) throw std::runtime_error(path_ + ": open for writing: " + std::strerror(errno));
    if (std::chrono::steady_clock::now() >= end) {
      throw std::runtime_error(path_ + ": no reader within " + std::to_string(timeout.count()) + " ms");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  // Blocking from now on: 8-byte writes to a pipe are atomic, and a full pipe waits for the reader.
  ::fcntl(fd_, F_SETFL, ::fcntl(fd_, F_GETFL) & ~O_NONBLOCK);
  for (std::size_t i = 0; i < axes_.size(); ++i) {
    if (!write_record(axes_[i], 0x02 | 0x80, static_cast<uint8_t>(i))) return;
  }
  for (std::size_t i = 0; i < buttons_.size(); ++i) {
    if (!write_record(buttons_[i], 0x01 | 0x80, static_cast<uint8_t>(i))) return;
  }
}

void FifoGamepad::disconnect() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

bool FifoGamepad::write_record(int16_t value, uint8_t type, uint8_t number) {
  if (fd_ < 0) return false;
  const auto record = encode_js_record(now_ms(), value, type, number);
  ssize_t n;
  do {
    n = ::write(fd_, record.data(), record.size());
  } while (n < 0 && errno == EINTR);
  if (n == static_cast<ssize_t>(record.size())) return true;
  disconnect();  // EPIPE: the reader closed its end
  return false;
}

bool FifoGamepad::set_axis(uint8_t number, int16_t value) {
  if (number >= axes_.size()) axes_.resize(number + 1u, 0);
  axes_[number] = value;
  return fd_ < 0 || write_record(value, 0x02, number);
}

bool FifoGamepad::set_button(uint8_t number, bool pressed) {
  if (number >= buttons_.size()) buttons_.resize(number + 1u, 0);
  buttons_[number] = pressed ? 1 : 0;
  return fd_ < 0 || write_record(pressed ? 1 : 0, 0x01, number);
}

}  // namespace pf::joystick_emulate
