// JsDevice over a FIFO carrying js_event records: framing, loss, reopen, rejected records.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <thread>

#include "joystick/js_device.hpp"

using namespace pf::joystick;
using namespace std::chrono_literals;

namespace {

class FifoDevice : public testing::Test {
 protected:
  void SetUp() override {
    static std::atomic<int> counter{0};
    dir_ = std::filesystem::temp_directory_path() /
           ("pf_joystick_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    std::filesystem::create_directories(dir_);
    fifo_ = (dir_ / "js").string();
    ASSERT_EQ(::mkfifo(fifo_.c_str(), 0600), 0) << std::strerror(errno);
  }
  void TearDown() override {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }

  // Non-blocking open fails (ENXIO) instead of hanging when no reader is there.
  int open_writer() const {
    const int fd = ::open(fifo_.c_str(), O_WRONLY | O_NONBLOCK | O_CLOEXEC);
    EXPECT_GE(fd, 0) << std::strerror(errno);
    return fd;
  }

  static void write_bytes(int fd, const uint8_t* data, std::size_t n) {
    ASSERT_EQ(::write(fd, data, n), static_cast<ssize_t>(n));
  }
  static void write_event(int fd, const JsEvent& e) {
    const auto bytes = encode_js_event(e);
    write_bytes(fd, bytes.data(), bytes.size());
  }

  // Reads until `count` events arrived or the device is lost.
  static ReadResult read_events(JsDevice& device, std::vector<JsEvent>& out, std::size_t count) {
    ReadResult r = ReadResult::Timeout;
    while (out.size() < count) {
      r = device.read(out, 1000ms);
      if (r != ReadResult::Events) break;
    }
    return r;
  }

  std::filesystem::path dir_;
  std::string fifo_;
};

JsEvent axis(uint8_t number, int16_t value, uint32_t t = 0) { return JsEvent{t, value, kJsTypeAxis, number}; }

}  // namespace

TEST_F(FifoDevice, NoWriterYetIsTimeoutNotLost) {
  JsDevice device(fifo_);
  std::string why;
  ASSERT_TRUE(device.open(&why)) << why;
  EXPECT_TRUE(device.is_open());
  EXPECT_EQ(device.name(), fifo_);  // a FIFO has no JSIOCGNAME
  std::vector<JsEvent> out;
  EXPECT_EQ(device.read(out, 30ms), ReadResult::Timeout);
  EXPECT_EQ(device.read(out, 0ms), ReadResult::Timeout);
  EXPECT_TRUE(device.is_open());
  EXPECT_TRUE(out.empty());

  // A writer that connects and leaves without writing: now the device is gone.
  const int w = open_writer();
  EXPECT_EQ(device.read(out, 0ms), ReadResult::Timeout);  // connected, nothing written
  ::close(w);
  EXPECT_EQ(device.read(out, 1000ms), ReadResult::Lost);
  EXPECT_FALSE(device.is_open());
  EXPECT_EQ(device.read(out, 10ms), ReadResult::Lost);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(device.name(), fifo_);  // still names what was lost
}

// What JsDevice relies on, measured on the kernel itself: a fresh FIFO reader sees no POLLHUP
// before the first writer (while read() would already return 0), and POLLHUP once it left.
TEST_F(FifoDevice, KernelFifoHangsUpOnlyAfterAWriterLeft) {
  const int r = ::open(fifo_.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  ASSERT_GE(r, 0);
  pollfd p{r, POLLIN, 0};
  EXPECT_EQ(::poll(&p, 1, 0), 0);
  const int w = open_writer();
  p.revents = 0;
  EXPECT_EQ(::poll(&p, 1, 0), 0);
  ::close(w);
  p.revents = 0;
  EXPECT_EQ(::poll(&p, 1, 0), 1);
  EXPECT_TRUE(p.revents & POLLHUP);
  ::close(r);
}

TEST_F(FifoDevice, WriterThreadRecordsArriveInOrderIncludingASplitOne) {
  JsDevice device(fifo_);
  ASSERT_TRUE(device.open(nullptr));
  const int w = open_writer();
  ASSERT_GE(w, 0);
  std::thread writer([&] {
    std::vector<uint8_t> batch;
    for (int i = 0; i < 3; ++i) {
      const auto b = encode_js_event(axis(static_cast<uint8_t>(i), static_cast<int16_t>(100 * i), 10u + i));
      batch.insert(batch.end(), b.begin(), b.end());
    }
    write_bytes(w, batch.data(), batch.size());
    const auto split = encode_js_event(JsEvent{20, 1, kJsTypeButton, 7});
    write_bytes(w, split.data(), 3);
    std::this_thread::sleep_for(20ms);
    write_bytes(w, split.data() + 3, split.size() - 3);
    ::close(w);
  });
  std::vector<JsEvent> out;
  const ReadResult last = read_events(device, out, 4);
  writer.join();
  ASSERT_EQ(out.size(), 4u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_TRUE(out[i].is_axis());
    EXPECT_EQ(out[i].number, i);
    EXPECT_EQ(out[i].value, 100 * i);
    EXPECT_EQ(out[i].time_ms, 10u + i);
  }
  EXPECT_TRUE(out[3].is_button());
  EXPECT_EQ(out[3].number, 7);
  EXPECT_EQ(out[3].value, 1);
  EXPECT_EQ(out[3].time_ms, 20u);
  EXPECT_EQ(device.rejected(), 0u);
  // The writer closed: Lost, in the same call as the last events or the next one.
  if (last == ReadResult::Events) {
    EXPECT_EQ(device.read(out, 1000ms), ReadResult::Lost);
  }
  EXPECT_FALSE(device.is_open());
  EXPECT_EQ(out.size(), 4u);
}

TEST_F(FifoDevice, PartialRecordIsKeptUntilTheRestArrives) {
  JsDevice device(fifo_);
  ASSERT_TRUE(device.open(nullptr));
  const int w = open_writer();
  ASSERT_GE(w, 0);
  const auto bytes = encode_js_event(axis(4, -32767, 99));
  write_bytes(w, bytes.data(), 5);
  std::vector<JsEvent> out;
  EXPECT_EQ(device.read(out, 20ms), ReadResult::Timeout);
  EXPECT_TRUE(out.empty());
  write_bytes(w, bytes.data() + 5, 3);
  EXPECT_EQ(device.read(out, 1000ms), ReadResult::Events);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].number, 4);
  EXPECT_EQ(out[0].value, -32767);
  EXPECT_EQ(out[0].time_ms, 99u);
  ::close(w);
}

TEST_F(FifoDevice, EventsBeforeTheWriterClosedAreDeliveredThenLost) {
  JsDevice device(fifo_);
  ASSERT_TRUE(device.open(nullptr));
  const int w = open_writer();
  ASSERT_GE(w, 0);
  write_event(w, axis(1, 5));
  write_event(w, axis(2, 6));
  ::close(w);  // gone before the reader looked
  std::vector<JsEvent> out;
  EXPECT_EQ(device.read(out, 1000ms), ReadResult::Events);
  EXPECT_EQ(out.size(), 2u);
  EXPECT_FALSE(device.is_open());
  EXPECT_EQ(device.read(out, 1000ms), ReadResult::Lost);
}

TEST_F(FifoDevice, ReopenedDeviceWaitsForANewWriter) {
  JsDevice device(fifo_);
  ASSERT_TRUE(device.open(nullptr));
  int w = open_writer();
  write_event(w, axis(0, 1));
  ::close(w);
  std::vector<JsEvent> out;
  EXPECT_EQ(read_events(device, out, 2), ReadResult::Lost);
  EXPECT_EQ(out.size(), 1u);

  std::string why;
  ASSERT_TRUE(device.open(&why)) << why;
  // The new descriptor does not inherit the hang-up of the writer that left.
  EXPECT_EQ(device.read(out, 20ms), ReadResult::Timeout);
  w = open_writer();
  write_event(w, axis(3, -7));
  EXPECT_EQ(device.read(out, 1000ms), ReadResult::Events);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[1].number, 3);
  EXPECT_EQ(out[1].value, -7);
  ::close(w);
  EXPECT_EQ(device.read(out, 1000ms), ReadResult::Lost);
}

TEST_F(FifoDevice, GarbageRecordsAreCountedAndSkipped) {
  JsDevice device(fifo_);
  ASSERT_TRUE(device.open(nullptr));
  const int w = open_writer();
  ASSERT_GE(w, 0);
  write_event(w, JsEvent{0, 0, 0x04, 0});           // unknown type
  write_event(w, JsEvent{0, 7, kJsTypeButton, 1});  // button value 7
  write_event(w, axis(2, 123));
  std::vector<JsEvent> out;
  EXPECT_EQ(device.read(out, 1000ms), ReadResult::Events);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].value, 123);
  EXPECT_EQ(device.rejected(), 2u);
  ::close(w);
}

TEST_F(FifoDevice, OnlyRejectedRecordsAreATimeout) {
  JsDevice device(fifo_);
  ASSERT_TRUE(device.open(nullptr));
  const int w = open_writer();
  ASSERT_GE(w, 0);
  write_event(w, JsEvent{0, 0, 0x10, 0});
  std::vector<JsEvent> out;
  EXPECT_EQ(device.read(out, 20ms), ReadResult::Timeout);
  EXPECT_EQ(device.rejected(), 1u);
  ::close(w);
}

TEST(JsDevice, OpenFailureSaysWhereAndWhy) {
  JsDevice device("/nonexistent-dir/js0");
  std::string why;
  EXPECT_FALSE(device.open(&why));
  EXPECT_FALSE(device.is_open());
  EXPECT_NE(why.find("/nonexistent-dir/js0"), std::string::npos) << why;
  EXPECT_NE(why.find(std::strerror(ENOENT)), std::string::npos) << why;
  std::vector<JsEvent> out;
  EXPECT_EQ(device.read(out, 10ms), ReadResult::Lost);
  EXPECT_EQ(device.name(), "/nonexistent-dir/js0");
}

TEST(JsDevice, AutoSearchesTheJoystickNodes) {
  JsDevice device("auto");
  std::string why;
  if (device.open(&why)) {
    EXPECT_NE(device.opened_path().find("/dev/input/js"), std::string::npos);
    device.close();
  } else {
    EXPECT_NE(why.find("/dev/input/js0..js31"), std::string::npos) << why;
  }
  EXPECT_FALSE(device.is_open());
}
