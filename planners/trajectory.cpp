#include "planners/trajectory.hpp"
// (implementation pending)
