#pragma once

#include <chrono>

namespace omninav {

// Milliseconds elapsed since `start` (steady clock): the stages' timings.
inline double ms_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

}  // namespace omninav
