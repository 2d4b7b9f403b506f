# The protocol as others read it: docs/odrive-can-simple.dbc checked against the firmware's CAN
# codec. The test only reads the DBC from the source tree, so it also runs cross-built under qemu.
dfcov_add_test(NAME test_dbc_matches_codec SOURCES test_dbc_matches_codec.cpp dbc_reader.cpp
               LIBS dfcov_common LABELS unit protocol)
target_compile_definitions(test_dbc_matches_codec PRIVATE
                           DFCOV_DBC_PATH="${PROJECT_SOURCE_DIR}/docs/odrive-can-simple.dbc")
