# planners/: the RAPPIDS planner. Knows nothing of forests or Embree: it sees
# a depth image, intrinsics, the estimated state and a goal.
# The candidate statuses and planner statistics the records share with the
# planner (header-only, no dependencies).
add_library(rappids_plan_stats INTERFACE)
target_include_directories(rappids_plan_stats INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
rappids_export_library(rappids_plan_stats plan_stats)

file(GLOB planners_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(rappids_planners ${planners_sources})
target_include_directories(rappids_planners PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(rappids_planners PUBLIC rappids_camera_model rappids_plan_stats Eigen3::Eigen)
rappids_export_library(rappids_planners planners)

# Tests may use scenes/ to render forests (the planner library itself may not).
rappids_add_tests_in(${CMAKE_CURRENT_SOURCE_DIR}/test LIBS rappids_planners rappids_planner_testing rappids_scenes LIBRARY)

# planners/testing: the test support every checker study and test shares (the
# one synthetic-strip generator in the original's convention, the one
# brute-force depth oracle). No Embree, no forests: a depth image is its world.
file(GLOB planner_testing_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/testing/*.cpp)
add_library(rappids_planner_testing ${planner_testing_sources})
target_include_directories(rappids_planner_testing PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(rappids_planner_testing PUBLIC rappids_planners rappids_camera_model rappids_check)
rappids_export_library(rappids_planner_testing planner_testing)
rappids_add_tests_in(${CMAKE_CURRENT_SOURCE_DIR}/testing/test LIBS rappids_planner_testing LIBRARY)
