// A fixed-capacity FIFO of timestamped values: the sensor latency model. A value pushed with a
// release time comes out of pop_due() once the clock reaches that time. No heap; N is the
// capacity; times are integer microseconds so that schedules do not drift in float.
#pragma once

#include <cstdint>

namespace leeway::sim {

/// Simulation time in microseconds.
using TimeUs = std::int64_t;

/// First-in first-out buffer of at most N values, each with a release time.
template <class T, int N>
class DelayLine {
  static_assert(N > 0, "DelayLine needs a positive capacity");

 public:
  /// Appends a value due at `release`; returns false (and drops nothing) when full.
  bool push(const T& value, TimeUs release) noexcept {
    if (count_ == N) return false;
    const int i = (head_ + count_) % N;
    items_[i] = value;
    release_[i] = release;
    ++count_;
    return true;
  }

  /// Removes every value due at `now` or earlier; the newest of them goes to `out`. Returns
  /// the number removed (0 leaves `out` untouched).
  int pop_due(TimeUs now, T& out) noexcept {
    int n = 0;
    while (count_ > 0 && release_[head_] <= now) {
      out = items_[head_];
      head_ = (head_ + 1) % N;
      --count_;
      ++n;
    }
    return n;
  }

  /// Drops everything.
  void clear() noexcept { head_ = count_ = 0; }
  int size() const noexcept { return count_; }
  static constexpr int capacity() noexcept { return N; }

 private:
  T items_[static_cast<unsigned>(N)]{};
  TimeUs release_[static_cast<unsigned>(N)]{};
  int head_{0};
  int count_{0};
};

}  // namespace leeway::sim
