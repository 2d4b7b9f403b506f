add_library(dfcov_common STATIC
  src/grid.cpp
  src/status.cpp
  src/odrive_can_simple.cpp
)
target_include_directories(dfcov_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dfcov_common PUBLIC Eigen3::Eigen)
dfcov_restricted(dfcov_common)
