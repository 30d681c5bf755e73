#include "scenes/mission.hpp"

#include <string>

#include "scenes/check.hpp"

namespace rappids {

void Mission::validate() const {
  for (std::size_t k = 0; k < 3; ++k) check::finite(check::indexed("Mission.start", k), start[static_cast<int>(k)]);
  for (std::size_t k = 0; k < 3; ++k) check::finite(check::indexed("Mission.goal", k), goal[static_cast<int>(k)]);
  for (std::size_t k = 0; k < 2; ++k) {
    check::finite(check::indexed("Mission.area_min", k), area_min[static_cast<int>(k)]);
    check::finite(check::indexed("Mission.area_max", k), area_max[static_cast<int>(k)]);
  }
  for (std::size_t k = 0; k < 2; ++k) {
    const int i = static_cast<int>(k);
    check::greater(check::indexed("Mission.area_max", k), area_max[i], area_min[i], check::indexed("area_min", k));
  }
}

}  // namespace rappids
