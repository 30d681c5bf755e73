# bench/sim: the simulated vehicle (dynamics, battery, motors, IMU, control,
# thrust adaptation). Knows nothing of forests or the planner.
file(GLOB sim_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(rappids_sim ${sim_sources})
target_include_directories(rappids_sim PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(rappids_sim PUBLIC rappids_check Eigen3::Eigen)
rappids_export_library(rappids_sim sim)

rappids_add_tests_in(${CMAKE_CURRENT_SOURCE_DIR}/test LIBS rappids_sim LIBRARY)
