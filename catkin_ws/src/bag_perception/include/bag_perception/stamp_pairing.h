// Pairs two message streams by stamp the moment the second of a pair arrives: a detector's
// boxes with the cloud they were seen in, which they follow by a varying delay.
//
// message_filters' ApproximateTime emits a pair only once it has seen a later message on
// every topic (it cannot know sooner that no closer match will come): one frame (33 ms at
// 30 Hz) after the pair is complete. Here the tolerance is kept below half the frame
// period, so at most one message of the other stream lies within it and the first match
// found is the nearest: nothing waits.
//
// Each stream is taken to arrive in stamp order (a camera's clouds, a detector's boxes):
// a message of one stream lets go of the other stream's held messages that are older than
// its stamp minus the tolerance, as none that could pair with them can still come. A
// stream out of order only loses pairs, never pairs wrongly.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <stdexcept>
#include <utility>

namespace bag_perception {

template <typename First, typename Second>
class StampPairer {
 public:
  // tolerance_ns: largest |stamp difference| of a pair (> 0); depth: unpaired messages
  // held per stream (>= 1), the oldest let go first.
  StampPairer(int64_t tolerance_ns, std::size_t depth) : tolerance_ns_(tolerance_ns), depth_(depth) {
    if (tolerance_ns <= 0) throw std::invalid_argument("stamp pairing tolerance must be > 0");
    if (depth < 1) throw std::invalid_argument("stamp pairing depth must be >= 1");
  }

  // The pair when a held Second lies within the tolerance (it is used up); else holds it.
  std::optional<std::pair<First, Second>> addFirst(int64_t stamp_ns, First first) {
    auto match = take(&seconds_, stamp_ns);
    dropOlder(&seconds_, stamp_ns);
    if (!match) {
      hold(&firsts_, stamp_ns, std::move(first));
      return std::nullopt;
    }
    return std::make_pair(std::move(first), std::move(*match));
  }

  std::optional<std::pair<First, Second>> addSecond(int64_t stamp_ns, Second second) {
    auto match = take(&firsts_, stamp_ns);
    dropOlder(&firsts_, stamp_ns);
    if (!match) {
      hold(&seconds_, stamp_ns, std::move(second));
      return std::nullopt;
    }
    return std::make_pair(std::move(*match), std::move(second));
  }

  std::size_t heldFirsts() const { return firsts_.size(); }
  std::size_t heldSeconds() const { return seconds_.size(); }

 private:
  template <typename T>
  using Held = std::deque<std::pair<int64_t, T>>;

  template <typename T>
  void hold(Held<T>* held, int64_t stamp_ns, T value) {
    held->emplace_back(stamp_ns, std::move(value));
    while (held->size() > depth_) held->pop_front();
  }

  template <typename T>
  void dropOlder(Held<T>* held, int64_t stamp_ns) {
    while (!held->empty() && held->front().first < stamp_ns - tolerance_ns_) held->pop_front();
  }

  // Removes and returns the held message nearest to stamp_ns within the tolerance.
  template <typename T>
  std::optional<T> take(Held<T>* held, int64_t stamp_ns) {
    auto best = held->end();
    int64_t best_gap = 0;
    for (auto it = held->begin(); it != held->end(); ++it) {
      const int64_t gap = it->first > stamp_ns ? it->first - stamp_ns : stamp_ns - it->first;
      if (gap <= tolerance_ns_ && (best == held->end() || gap < best_gap)) {
        best = it;
        best_gap = gap;
      }
    }
    if (best == held->end()) return std::nullopt;
    T value = std::move(best->second);
    held->erase(best);
    return value;
  }

  int64_t tolerance_ns_;
  std::size_t depth_;
  Held<First> firsts_;
  Held<Second> seconds_;
};

}  // namespace bag_perception
