// delta_spinal_emulator: the emulated Spinal board alone, on a pty, at 1 kHz real time with a
// robot at rest (until delta_sim drives it with physics). Prints the pty path to connect to.
//   delta_spinal_emulator [--seconds S] [--link PATH]   (PATH: a symlink to the pty, e.g. /tmp/spinal)
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <thread>

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include "delta/spinal_bridge/serial_port.hpp"
#include "emulated_spinal/spinal_emulator.hpp"

namespace {
volatile sig_atomic_t g_stop = 0;
void OnSignal(int) { g_stop = 1; }
}  // namespace

int main(int argc, char** argv) {
  double seconds = 1e9;
  std::string link;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--seconds"))
      seconds = std::atof(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--link"))
      link = argv[i + 1];
    else {
      std::fprintf(stderr, "delta_spinal_emulator: unknown flag %s\n", argv[i]);
      return 2;
    }
  }
  signal(SIGINT, OnSignal);
  signal(SIGTERM, OnSignal);
  const auto pty = delta::spinal_bridge::OpenPty();
  fcntl(pty.master, F_SETFL, fcntl(pty.master, F_GETFL) | O_NONBLOCK);
  if (!link.empty()) {
    unlink(link.c_str());
    if (symlink(pty.slave_path.c_str(), link.c_str()) != 0) {
      std::fprintf(stderr, "delta_spinal_emulator: cannot link %s: %s\n", link.c_str(), std::strerror(errno));
      return 1;
    }
  }
  std::printf("pty: %s\n", pty.slave_path.c_str());
  std::fflush(stdout);
  delta::sim::SpinalEmulator board;
  delta::sim::BoardSensors sensors;
  const auto t0 = std::chrono::steady_clock::now();
  auto next = t0;
  uint8_t buf[4096];
  bool was_armed = false, was_landing = false;
  while (!g_stop) {
    const auto now = std::chrono::steady_clock::now();
    const int64_t ns = std::chrono::duration_cast<std::chrono::nanoseconds>(now - t0).count();
    if (ns > static_cast<int64_t>(seconds * 1e9)) break;
    for (;;) {
      const ssize_t n = read(pty.master, buf, sizeof buf);
      if (n <= 0) break;
      const auto reply = board.OnBytes(std::span<const uint8_t>(buf, static_cast<size_t>(n)), ns);
      if (!reply.empty() && write(pty.master, reply.data(), reply.size()) < 0) break;
    }
    const auto out = board.Step(ns, sensors);
    // State changes on stdout, for logs and tests.
    const bool armed = board.outputs().armed, landing = board.outputs().force_landing;
    if (armed != was_armed || landing != was_landing) {
      std::printf("board: %s%s (t=%.3f s)\n", armed ? "ARMED" : "DISARMED", landing ? ", FORCE_LANDING" : "",
                  ns * 1e-9);
      std::fflush(stdout);
      was_armed = armed;
      was_landing = landing;
    }
    // Nothing is sent while no host holds the pty (writes would fill its buffer).
    if (!out.empty() && write(pty.master, out.data(), out.size()) < 0 && errno != EAGAIN && errno != EIO) break;
    next += std::chrono::milliseconds(1);
    std::this_thread::sleep_until(next);
  }
  if (!link.empty()) unlink(link.c_str());
  close(pty.master);
  return 0;
}
