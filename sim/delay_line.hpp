#pragma once
// A FIFO of samples held back by a measurement latency: pushed at the back, taken from the front.
// A ring that keeps its storage, so a steady stream allocates nothing once the ring has held the
// most samples the latency spans; std::deque allocates and frees a block every few samples.
#include <algorithm>
#include <cstddef>
#include <utility>
#include <vector>

namespace pf::sim {

template <typename T>
class DelayLine {
 public:
  bool empty() const { return size_ == 0; }
  std::size_t size() const { return size_; }
  const T& front() const { return ring_[head_]; }

  void push_back(const T& sample) {
    if (size_ == ring_.size()) grow();
    ring_[(head_ + size_) % ring_.size()] = sample;
    ++size_;
  }
  // Only when not empty().
  void pop_front() {
    head_ = (head_ + 1) % ring_.size();
    --size_;
  }

 private:
  void grow() {
    std::vector<T> bigger;
    bigger.reserve(std::max<std::size_t>(4, 2 * ring_.size()));
    for (std::size_t i = 0; i < size_; ++i) bigger.push_back(std::move(ring_[(head_ + i) % ring_.size()]));
    bigger.resize(bigger.capacity());
    ring_ = std::move(bigger);
    head_ = 0;
  }

  std::vector<T> ring_;
  std::size_t head_ = 0;
  std::size_t size_ = 0;
};

}  // namespace pf::sim
