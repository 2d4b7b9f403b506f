# The DDS data types: idlc turns dfcov.idl into C (dfcov.h, dfcov.c) at build time, compiled
# into the static library dfcov_idl. Consumers include "dfcov.h" and link CycloneDDS::ddsc.
find_package(CycloneDDS REQUIRED)
# Visible to firmware/dds, tests/dds and whoever else links the link or the types.
set_target_properties(CycloneDDS::ddsc PROPERTIES IMPORTED_GLOBAL TRUE)

# Cross builds: find_package above read the target's package (/usr/lib/<triplet>/cmake), which
# has no idlc; Cyclone's idlc_generate then runs the build machine's (find_program outside the
# find root: /usr/bin/idlc, cyclonedds-tools). The C it writes is architecture-independent but
# must match libddsc's version (the type descriptors' layout), so the two are compared here.
if(CMAKE_CROSSCOMPILING)
  find_program(_idlc_executable idlc NO_CMAKE_FIND_ROOT_PATH REQUIRED)
  execute_process(COMMAND ${_idlc_executable} -v OUTPUT_VARIABLE _dfcov_idlc_version ERROR_QUIET
                  OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(NOT _dfcov_idlc_version MATCHES " ${CycloneDDS_VERSION}$")
    message(FATAL_ERROR "${_idlc_executable} is '${_dfcov_idlc_version}', the target's Cyclone DDS is "
                        "${CycloneDDS_VERSION}: install the same version of cyclonedds-tools and cyclonedds-dev:<arch>")
  endif()
endif()

# `final` is 0.10.2's default too; saying it keeps the wire format fixed if a later idlc
# changes its default to `appendable` (and silences its warning).
idlc_generate(TARGET dfcov_idl_generated FILES ${CMAKE_CURRENT_SOURCE_DIR}/dfcov.idl
              DEFAULT_EXTENSIBILITY final)

# idlc_generate makes an INTERFACE library that hands its .c files to every consumer; wrap
# them once in a static library so each type is compiled exactly once.
add_library(dfcov_idl STATIC)
target_link_libraries(dfcov_idl PRIVATE dfcov_idl_generated)
target_include_directories(dfcov_idl PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(dfcov_idl PUBLIC CycloneDDS::ddsc)
set_target_properties(dfcov_idl PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The loopback-only Cyclone configuration (config/cyclonedds-loopback.xml, docs/dds.md). Every
# test, demo and launcher on a shared machine puts this in its environment, e.g.
#   set_tests_properties(t PROPERTIES ENVIRONMENT "${DFCOV_CYCLONEDDS_ENV}")
set(DFCOV_CYCLONEDDS_CONFIG ${PROJECT_SOURCE_DIR}/config/cyclonedds-loopback.xml
    CACHE INTERNAL "Cyclone DDS configuration file used by every test and launcher")
set(DFCOV_CYCLONEDDS_URI "file://${DFCOV_CYCLONEDDS_CONFIG}"
    CACHE INTERNAL "CYCLONEDDS_URI value of the loopback configuration")
set(DFCOV_CYCLONEDDS_ENV "CYCLONEDDS_URI=${DFCOV_CYCLONEDDS_URI}"
    CACHE INTERNAL "ENVIRONMENT entry that puts Cyclone DDS on loopback")
