#include "delta/spinal_bridge/serial_port.hpp"

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

namespace delta::spinal_bridge {

namespace {

speed_t BaudConstant(int baud) {
  switch (baud) {
    case 115200:
      return B115200;
    case 230400:
      return B230400;
    case 460800:
      return B460800;
    case 921600:
      return B921600;
    case 1000000:
      return B1000000;
    default:
      return 0;
  }
}

void MakeRaw(int fd, speed_t speed) {
  termios t{};
  if (tcgetattr(fd, &t) != 0) return;  // not a tty (e.g. a FIFO in tests): nothing to set
  cfmakeraw(&t);
  t.c_cflag |= CLOCAL | CREAD;
  t.c_cflag &= ~(CSTOPB | CRTSCTS | PARENB);
  t.c_cflag = (t.c_cflag & ~CSIZE) | CS8;
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  if (speed) {
    cfsetispeed(&t, speed);
    cfsetospeed(&t, speed);
  }
  tcsetattr(fd, TCSANOW, &t);
}

}  // namespace

SerialPort::~SerialPort() { Close(); }

bool SerialPort::Open(const std::string& path, int baud, std::string* error) {
  Close();
  const speed_t speed = BaudConstant(baud);
  if (!speed) {
    if (error) *error = "serial '" + path + "': unsupported baud rate " + std::to_string(baud);
    return false;
  }
  fd_ = open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) {
    if (error) *error = "serial '" + path + "': " + std::strerror(errno);
    return false;
  }
  MakeRaw(fd_, speed);
  path_ = path;
  return true;
}

void SerialPort::Close() {
  if (fd_ >= 0) close(fd_);
  fd_ = -1;
}

long SerialPort::Read(std::span<uint8_t> buf, int timeout_ms, int wake_fd) {
  if (fd_ < 0) return -1;
  pollfd fds[2] = {{fd_, POLLIN, 0}, {wake_fd, POLLIN, 0}};
  const int r = poll(fds, wake_fd >= 0 ? 2 : 1, timeout_ms);
  if (r == 0) return 0;
  if (r < 0) return errno == EINTR ? 0 : -1;
  if (wake_fd >= 0 && (fds[1].revents & POLLIN)) {
    uint64_t count;
    const ssize_t w = read(wake_fd, &count, sizeof count);  // an eventfd: resets it
    (void)w;
    if (!(fds[0].revents & POLLIN)) return 0;
  }
  pollfd& p = fds[0];
  if (p.revents & (POLLERR | POLLNVAL)) {
    Close();
    return -1;
  }
  const ssize_t n = read(fd_, buf.data(), buf.size());
  if (n > 0) return n;
  if (n < 0 && (errno == EAGAIN || errno == EINTR)) return 0;
  // EOF or EIO: the device went away (a pty whose master closed reads EIO).
  Close();
  return -1;
}

bool SerialPort::Write(std::span<const uint8_t> bytes) {
  size_t done = 0;
  while (fd_ >= 0 && done < bytes.size()) {
    const ssize_t n = write(fd_, bytes.data() + done, bytes.size() - done);
    if (n > 0) {
      done += static_cast<size_t>(n);
    } else if (n < 0 && (errno == EAGAIN || errno == EINTR)) {
      pollfd p{fd_, POLLOUT, 0};
      poll(&p, 1, 10);
    } else {
      Close();
      return false;
    }
  }
  return done == bytes.size();
}

PtyPair OpenPty() {
  PtyPair p;
  p.master = posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (p.master < 0 || grantpt(p.master) != 0 || unlockpt(p.master) != 0) {
    throw std::runtime_error(std::string("openpty: ") + std::strerror(errno));
  }
  const char* name = ptsname(p.master);
  if (!name) throw std::runtime_error(std::string("ptsname: ") + std::strerror(errno));
  p.slave_path = name;
  MakeRaw(p.master, 0);
  return p;
}

}  // namespace delta::spinal_bridge
