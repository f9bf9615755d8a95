#pragma once
// Fixed-capacity sample window with percentile queries (allocation-free after construction).
#include <algorithm>
#include <cstddef>
#include <vector>

namespace delta::runtime {

class SampleWindow {
 public:
  explicit SampleWindow(size_t capacity = 1024) : buf_(capacity), scratch_(capacity) {}
  void Add(double v) {
    buf_[next_] = v;
    next_ = (next_ + 1) % buf_.size();
    if (count_ < buf_.size()) ++count_;
    sum_ += v;
    ++total_;
    max_ = std::max(max_, v);
  }
  // q in [0, 1] over the last `capacity` samples; 0 when empty.
  double Quantile(double q) const {
    if (count_ == 0) return 0.0;
    std::copy(buf_.begin(), buf_.begin() + static_cast<long>(count_), scratch_.begin());
    auto k = static_cast<long>(q * static_cast<double>(count_ - 1) + 0.5);
    std::nth_element(scratch_.begin(), scratch_.begin() + k, scratch_.begin() + static_cast<long>(count_));
    return scratch_[static_cast<size_t>(k)];
  }
  double mean() const { return total_ ? sum_ / static_cast<double>(total_) : 0.0; }
  double max() const { return max_; }
  size_t total() const { return total_; }

 private:
  std::vector<double> buf_;
  mutable std::vector<double> scratch_;
  size_t next_ = 0, count_ = 0, total_ = 0;
  double sum_ = 0.0, max_ = 0.0;
};

}  // namespace delta::runtime
