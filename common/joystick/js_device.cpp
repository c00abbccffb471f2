#include "joystick/js_device.hpp"

#include <fcntl.h>
#include <linux/joystick.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>

namespace pf::joystick {
namespace {

constexpr int kAutoDevices = 32;
// Bounds one read() call's work so a flooding writer cannot keep the caller from its other duties.
constexpr int kMaxChunksPerRead = 16;
constexpr std::size_t kChunkBytes = 64 * kJsEventSize;

std::string errno_text(int err) { return std::strerror(err); }

}  // namespace

JsDevice::JsDevice(std::string path) : path_(std::move(path)) {}

JsDevice::~JsDevice() { close(); }

bool JsDevice::open(std::string* why) {
  if (is_open()) return true;
  if (path_ != "auto") {
    int err = 0;
    return open_path(path_, why, &err);
  }
  std::string reasons;
  for (int i = 0; i < kAutoDevices; ++i) {
    std::string reason;
    int err = 0;
    if (open_path("/dev/input/js" + std::to_string(i), &reason, &err)) return true;
    // Absent devices are the usual case; only the ones that exist but failed are worth telling.
    if (err != ENOENT) reasons += (reasons.empty() ? "" : "; ") + reason;
  }
  if (why)
    *why = "auto: no joystick in /dev/input/js0..js31 opens" + (reasons.empty() ? "" : " (" + reasons + ")");
  return false;
}

bool JsDevice::open_path(const std::string& path, std::string* why, int* err) {
  // O_NONBLOCK also lets a FIFO open before any writer exists.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    *err = errno;
    if (why) *why = path + ": " + errno_text(*err);
    return false;
  }
  fd_ = fd;
  opened_path_ = path;
  device_name_.clear();
  pending_.clear();
  struct stat st {};
  if (::fstat(fd, &st) == 0 && S_ISCHR(st.st_mode)) {
    std::array<char, 128> buf{};
    if (::ioctl(fd, JSIOCGNAME(buf.size() - 1), buf.data()) > 0) device_name_ = buf.data();
  }
  return true;
}

void JsDevice::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  pending_.clear();
}

// After a loss this still names the device that was lost.
std::string JsDevice::name() const {
  const std::string& path = opened_path_.empty() ? path_ : opened_path_;
  return device_name_.empty() ? path : path + " (" + device_name_ + ")";
}

bool JsDevice::drain(std::vector<JsEvent>& out) {
  std::array<uint8_t, kChunkBytes> chunk{};
  for (int i = 0; i < kMaxChunksPerRead; ++i) {
    const ssize_t n = ::read(fd_, chunk.data(), chunk.size());
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) return true;
    if (n <= 0) {  // EOF (the writer of a FIFO closed), ENODEV (unplugged) or another error
      close();
      return false;
    }
    pending_.insert(pending_.end(), chunk.begin(), chunk.begin() + n);
    std::size_t used = 0;
    for (; used + kJsEventSize <= pending_.size(); used += kJsEventSize) {
      if (const auto e = decode_js_event(pending_.data() + used)) {
        out.push_back(*e);
      } else {
        ++rejected_;
      }
    }
    pending_.erase(pending_.begin(), pending_.begin() + static_cast<std::ptrdiff_t>(used));
    // No stop at a short read: reading on to EAGAIN also finds an EOF right behind the data.
  }
  return true;
}

ReadResult JsDevice::read(std::vector<JsEvent>& out, std::chrono::milliseconds timeout) {
  if (!is_open()) return ReadResult::Lost;
  using Clock = std::chrono::steady_clock;
  const auto deadline = Clock::now() + std::max(timeout, std::chrono::milliseconds(0));
  const std::size_t before = out.size();
  while (true) {
    const auto left = std::chrono::ceil<std::chrono::milliseconds>(deadline - Clock::now());
    pollfd p{fd_, POLLIN, 0};
    const int r = ::poll(&p, 1, static_cast<int>(std::max<int64_t>(left.count(), 0)));
    if (r < 0) {
      if (errno == EINTR) continue;
      close();
      return out.size() > before ? ReadResult::Events : ReadResult::Lost;
    }
    if (r > 0) {
      // A FIFO reports POLLHUP only after a writer has come and gone, never while none has
      // connected yet; with POLLHUP, read() returns what is left and then 0.
      if (p.revents & (POLLIN | POLLHUP)) {
        if (!drain(out)) return out.size() > before ? ReadResult::Events : ReadResult::Lost;
      } else {  // POLLERR, POLLNVAL
        close();
        return out.size() > before ? ReadResult::Events : ReadResult::Lost;
      }
    }
    // Keep waiting while only part of a record (or only rejected records) came in.
    if (out.size() > before) return ReadResult::Events;
    if (Clock::now() >= deadline) return ReadResult::Timeout;
  }
}

}  // namespace pf::joystick
