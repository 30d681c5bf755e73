#include "scenes/ground.hpp"

#include <algorithm>

namespace rappids {

double Ground::max_height() const {
  if (!rough || heights.empty()) return z0;
  return *std::max_element(heights.begin(), heights.end());
}

double Ground::min_height() const {
  if (!rough || heights.empty()) return z0;
  return *std::min_element(heights.begin(), heights.end());
}

}  // namespace rappids
