#pragma once
// I/O that a component owns outside DDS (the Spinal bridge's serial link). The component declares
// it (Declarations::ExternalIo) and the runtime drives it: in real time it hands the I/O a way to
// run the component's executor at once when data arrives; in simulated time it has the I/O wait
// for the bytes a lockstep step announces and report the bytes it wrote.
#include <cstdint>
#include <map>
#include <mutex>
#include <string>

namespace delta::runtime {

// Implemented by the executor that runs a component's steps (real time).
class RunRequester {
 public:
  virtual ~RunRequester() = default;
  virtual void RequestRun() = 0;
};

class ExternalIo {
 public:
  virtual ~ExternalIo() = default;
  // Simulated time only: before the ticks of a lockstep step, wait until the data the step's
  // SimClock announces (`expected`, per channel name) has arrived.
  virtual void LockstepWait(const std::map<std::string, uint64_t>& expected) = 0;
  // Simulated time only: add what this I/O wrote, per channel name, to the step's ack.
  virtual void AddLockstepCounts(std::map<std::string, uint64_t>& written) const = 0;

  // Run the owning component's executor now rather than at its next activation (a sensor frame
  // arrived). Thread-safe; does nothing before the component is hosted, after the host stops and
  // in simulated time (where the I/O happens inside the step).
  void RequestRun() const {
    std::lock_guard l(mu_);
    if (run_requester_) run_requester_->RequestRun();
  }
  // Returns only when no RequestRun is under way: after SetRunRequester(nullptr) the old requester
  // (an executor about to be destroyed) is never touched again. An atomic pointer alone let the I/O
  // thread load it just before the reset and call it while the host deleted it (TSan, CI).
  void SetRunRequester(RunRequester* r) {
    std::lock_guard l(mu_);
    run_requester_ = r;
  }

 private:
  mutable std::mutex mu_;
  RunRequester* run_requester_ = nullptr;
};

}  // namespace delta::runtime
