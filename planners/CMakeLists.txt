# planners/: the RAPPIDS planner. Knows nothing of forests or Embree: it sees
# a depth image, intrinsics, the estimated state and a goal.
add_library(rappids_planners
  trajectory.cpp
)
target_include_directories(rappids_planners PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rappids_planners PUBLIC rappids_camera_model Eigen3::Eigen)
