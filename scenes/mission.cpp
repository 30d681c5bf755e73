#include "scenes/mission.hpp"

#include <stdexcept>

namespace rappids {

void Mission::validate() const {
  if (!start.allFinite()) throw std::invalid_argument("Mission.start is not finite");
  if (!goal.allFinite()) throw std::invalid_argument("Mission.goal is not finite");
  if (!area_min.allFinite() || !area_max.allFinite()) throw std::invalid_argument("Mission.area is not finite");
  if (!(area_min.x() < area_max.x()) || !(area_min.y() < area_max.y()))
    throw std::invalid_argument("Mission.area is empty: area_min must be below area_max on x and y");
}

}  // namespace rappids
