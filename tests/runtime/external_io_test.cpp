// A component's I/O thread asks its executor for a run; the host takes that away before it
// destroys the executor, and the taking away must wait for a request under way (CI's TSan saw
// the I/O thread call an executor the host was deleting).
#include "delta/runtime/external_io.hpp"

#include <atomic>
#include <chrono>
#include <thread>

#include <gtest/gtest.h>

namespace delta::runtime {
namespace {

using namespace std::chrono_literals;

class NoLockstepIo final : public ExternalIo {
 public:
  void LockstepWait(const std::map<std::string, uint64_t>&) override {}
  void AddLockstepCounts(std::map<std::string, uint64_t>&) const override {}
};

// Stands for an executor whose RequestRun takes a while (a DDS guard condition under load).
class SlowRequester final : public RunRequester {
 public:
  void RequestRun() override {
    entered.store(true);
    std::this_thread::sleep_for(50ms);
    finished.store(true);
    calls.fetch_add(1);
  }
  std::atomic<bool> entered{false};
  std::atomic<bool> finished{false};
  std::atomic<int> calls{0};
};

TEST(ExternalIoTest, TakingTheRequesterAwayWaitsForARequestUnderWay) {
  NoLockstepIo io;
  SlowRequester requester;
  io.SetRunRequester(&requester);
  std::thread io_thread([&] { io.RequestRun(); });
  while (!requester.entered.load()) std::this_thread::yield();
  io.SetRunRequester(nullptr);
  // Past this point the host may destroy the requester: it must no longer be in use.
  EXPECT_TRUE(requester.finished.load());
  io_thread.join();
  io.RequestRun();
  EXPECT_EQ(requester.calls.load(), 1) << "a request after the reset reached the old requester";
}

}  // namespace
}  // namespace delta::runtime
