# What `cmake --install` puts where (docs/install.md). The libraries an integrator links into
# their own robot software are the restricted ones; the edge libraries stay inside our programs.
include(CMakePackageConfigHelpers)

set(DFCOV_PACKAGE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/dfcov)
set(dfcov_exported_libraries dfcov_common dfcov_controller dfcov_drive)

foreach(lib IN LISTS dfcov_exported_libraries)
  string(REPLACE "dfcov_" "" exported_name ${lib})
  set_target_properties(${lib} PROPERTIES EXPORT_NAME ${exported_name})
endforeach()
install(TARGETS ${dfcov_exported_libraries} EXPORT dfcovTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/common/include/ ${PROJECT_SOURCE_DIR}/firmware/controller/include/
                  ${PROJECT_SOURCE_DIR}/firmware/drive/include/
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT dfcovTargets NAMESPACE dfcov:: DESTINATION ${DFCOV_PACKAGE_DIR})

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/dfcovConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/dfcovConfig.cmake INSTALL_DESTINATION ${DFCOV_PACKAGE_DIR})
# 0.x: a new minor version may change the interfaces.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/dfcovConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/dfcovConfig.cmake ${PROJECT_BINARY_DIR}/dfcovConfigVersion.cmake
        DESTINATION ${DFCOV_PACKAGE_DIR})

# The programs that exist in this build (the cross presets build fewer), and what they read.
set(DFCOV_INSTALLED_PROGRAMS "")
foreach(program dfagent dfestop dfbase dfmonitor dfsim dfdrives dflaunch)
  if(TARGET ${program})
    install(TARGETS ${program} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
    list(APPEND DFCOV_INSTALLED_PROGRAMS ${program})
  endif()
endforeach()
install(FILES ${PROJECT_SOURCE_DIR}/config/cyclonedds-loopback.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/dfcov)
install(FILES ${PROJECT_SOURCE_DIR}/docs/odrive-can-simple.dbc DESTINATION ${CMAKE_INSTALL_DATADIR}/dfcov)
