#include "delta/spinal_bridge/serial_port.hpp"

#include <gtest/gtest.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include "delta/spinal/frame.hpp"

namespace delta::spinal_bridge {
namespace {

TEST(SerialPortTest, ExchangesFramesOverAPtyAndNoticesWhenTheOtherSideGoes) {
  PtyPair pty = OpenPty();
  SerialPort port;
  std::string error;
  ASSERT_TRUE(port.Open(pty.slave_path, 921600, &error)) << error;
  const auto query = spinal::EncodeFrame(spinal::kTopicPublisher, {});
  ASSERT_TRUE(port.Write(query));
  uint8_t buf[64];
  ssize_t n = 0;
  for (int i = 0; i < 100 && n == 0; ++i) {
    n = read(pty.master, buf, sizeof buf);
    if (n < 0) n = 0;
    if (n == 0) usleep(1000);
  }
  ASSERT_EQ(n, 8);
  EXPECT_EQ(std::vector<uint8_t>(buf, buf + n), query);
  const auto reply = spinal::EncodeFrame(spinal::kTopicTime, std::vector<uint8_t>(8, 0));
  ASSERT_EQ(write(pty.master, reply.data(), reply.size()), static_cast<ssize_t>(reply.size()));
  std::vector<uint8_t> got;
  for (int i = 0; i < 100 && got.size() < reply.size(); ++i) {
    const long r = port.Read(std::span(buf), 10);
    ASSERT_GE(r, 0);
    got.insert(got.end(), buf, buf + r);
  }
  EXPECT_EQ(got, reply);
  close(pty.master);  // the board (or emulator) went away
  long r = 0;
  for (int i = 0; i < 100 && r >= 0; ++i) r = port.Read(std::span(buf), 10);
  EXPECT_EQ(r, -1);
  EXPECT_FALSE(port.is_open());
}

// The bridge's writer sleeps in Read; a queued command wakes it through an eventfd.
TEST(SerialPortTest, ReadReturnsEarlyWhenItsWakeFdIsSignalledAndStillDeliversData) {
  PtyPair pty = OpenPty();
  SerialPort port;
  std::string error;
  ASSERT_TRUE(port.Open(pty.slave_path, 921600, &error)) << error;
  const int wake = eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  ASSERT_GE(wake, 0);
  const uint64_t one = 1;
  ASSERT_EQ(write(wake, &one, sizeof one), static_cast<ssize_t>(sizeof one));
  uint8_t buf[64];
  // A one-minute timeout: only the wake-up can end this call in a test run.
  EXPECT_EQ(port.Read(std::span(buf), 60'000, wake), 0);
  uint64_t count = 0;
  EXPECT_LT(read(wake, &count, sizeof count), 0) << "the wake-up was consumed";
  const uint8_t data[3] = {1, 2, 3};
  ASSERT_EQ(write(pty.master, data, sizeof data), 3);
  long r = 0;
  for (int i = 0; i < 100 && r == 0; ++i) r = port.Read(std::span(buf), 10, wake);
  EXPECT_EQ(r, 3);
  close(wake);
  close(pty.master);
}

TEST(SerialPortTest, MissingDeviceAndBadBaudAreErrorsThatNameThem) {
  SerialPort port;
  std::string error;
  EXPECT_FALSE(port.Open("/dev/does-not-exist", 921600, &error));
  EXPECT_EQ(error, "serial '/dev/does-not-exist': No such file or directory");
  EXPECT_FALSE(port.Open("/dev/null", 12345, &error));
  EXPECT_EQ(error, "serial '/dev/null': unsupported baud rate 12345");
}

}  // namespace
}  // namespace delta::spinal_bridge
