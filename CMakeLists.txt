cmake_minimum_required(VERSION 3.22)
project(dfcov VERSION 0.1.0 LANGUAGES CXX)

# The controller library (common + firmware/controller) builds everywhere, cross builds
# included; the host simulator and the benchmarks need host libraries and are optional.
option(DFCOV_BUILD_HOST_SIM "Build the host simulator (dfsim) and its tests" ON)
option(DFCOV_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(DFCOV_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
# The Cyclone DDS link and its message types; the cross presets link the target's Cyclone from
# Debian multiarch (docs/cross-build.md).
option(DFCOV_BUILD_DDS "Build the DDS types (idl/) and the DDS link (firmware/dds)" ON)
if(DFCOV_BUILD_DDS)
  enable_language(C)  # idlc generates C sources
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

# The Python binding of the in-process simulator (pybind11, python/), for researchers: host
# builds only. A Python module is a shared object, so every static library it links must be
# position-independent; that is set here, before any target exists, and only for such builds
# (cross builds, and the sanitizer and fuzz presets, which set DFCOV_BUILD_PYTHON OFF, keep
# their code as it was). tests/unit/check_symbols.sh allows the one symbol PIC adds.
option(DFCOV_BUILD_PYTHON "Build the Python module dfcov (needs pybind11-dev, python3-dev)" ON)
set(DFCOV_PYTHON_MODULE OFF)
if(DFCOV_BUILD_PYTHON AND DFCOV_BUILD_HOST_SIM AND NOT CMAKE_CROSSCOMPILING)
  set(DFCOV_PYTHON_MODULE ON)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

include(GNUInstallDirs)
include(cmake/dfcov_flags.cmake)

# dfcov/version.hpp: every program's --version and the outputs name the version and commit.
set(DFCOV_GENERATED_DIR ${CMAKE_BINARY_DIR}/generated)
add_custom_target(dfcov_version_header
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUT_DIR=${DFCOV_GENERATED_DIR}
          -DVERSION=${PROJECT_VERSION} -P ${CMAKE_SOURCE_DIR}/cmake/dfcov_version_header.cmake
  BYPRODUCTS ${DFCOV_GENERATED_DIR}/dfcov/version.hpp
  COMMENT "dfcov/version.hpp")
add_library(dfcov_version INTERFACE)
target_include_directories(dfcov_version INTERFACE ${DFCOV_GENERATED_DIR})
add_dependencies(dfcov_version dfcov_version_header)

add_subdirectory(common)
add_subdirectory(firmware)
if(DFCOV_BUILD_DDS)
  add_subdirectory(idl)
  add_subdirectory(firmware/dds)
endif()
if(DFCOV_BUILD_HOST_SIM)
  add_subdirectory(host_sim)
endif()
if(DFCOV_PYTHON_MODULE)
  add_subdirectory(python)
endif()

# cmake --install: the programs, and the restricted libraries with their headers as a CMake
# package (find_package(dfcov) gives dfcov::common, dfcov::controller, dfcov::drive).
include(cmake/dfcov_install.cmake)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
if(DFCOV_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
