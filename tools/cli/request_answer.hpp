#pragma once
// The request/answer pattern of `delta cmd` and `delta ee`: wait (within one deadline) until the
// request writer has a reader, then for the latched answer that names the request.
#include <chrono>
#include <optional>
#include <thread>

#include "delta/runtime/topic.hpp"

namespace delta::tools {

class Deadline {
 public:
  explicit Deadline(double seconds)
      : end_(std::chrono::steady_clock::now() +
             std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(seconds))) {}
  bool passed() const { return std::chrono::steady_clock::now() >= end_; }

 private:
  std::chrono::steady_clock::time_point end_;
};

// True when `w` has matched a reader before the deadline. The first match is usually not the
// only reader: once it is there, the count must hold still for 100 ms (within the deadline), so
// that a recorder beside the supervisor has matched too and records the request (a two-host run
// recorded 2 of its 4 requests when the supervisor across the link matched first).
template <class W>
bool WaitMatched(const W& w, const Deadline& d) {
  while (w.matched() == 0 && !d.passed()) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  auto count = w.matched();
  for (auto still = std::chrono::steady_clock::now();
       count > 0 && !d.passed() && std::chrono::steady_clock::now() - still < std::chrono::milliseconds(100);) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (w.matched() != count) count = w.matched(), still = std::chrono::steady_clock::now();
  }
  return count > 0;
}

// The first sample of `r` for which `answers` holds, or nothing by the deadline.
template <class T, class Pred>
std::optional<T> AwaitAnswer(const runtime::Reader<T>& r, const Deadline& d, Pred answers) {
  T s{};
  while (!d.passed()) {
    if (r.TakeLatest(s) && answers(s)) return s;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return std::nullopt;
}

// The answering component's latched sample on `r`: its arrival shows that component has
// discovered this participant, and a request written before it can be dropped by a component
// that does not know the new writer yet (seen right after a link's return). Nothing by the
// deadline: the answer's own wait then says so.
template <class T>
void AwaitDiscovered(const runtime::Reader<T>& r, const Deadline& d) {
  AwaitAnswer(r, d, [](const T&) { return true; });
}

}  // namespace delta::tools
