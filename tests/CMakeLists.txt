# Unit tests per folder, integration tests across processes. Every test is registered with ctest.
zimp_add_test(lcmtypes_test
  SOURCES lcmtypes/roundtrip_test.cpp lcmtypes/fingerprint_test.cpp
  LIBS zimp_lcmtypes LABELS lcmtypes)
# The count-safe decoder, also under the sanitizers (scripts/test).
zimp_add_test(lcmtypes_safe_decode_test SOURCES lcmtypes/safe_decode_test.cpp LIBS zimp_lcm_schema LABELS asan)
add_executable(lcmtypes_fingerprints lcmtypes/fingerprints_main.cpp)
target_link_libraries(lcmtypes_fingerprints PRIVATE zimp_lcmtypes)
# lcm-spy needs every type in the jar.
add_test(NAME lcmtypes_jar_has_every_type
  COMMAND sh -c "for f in ${PROJECT_SOURCE_DIR}/lcmtypes/*.lcm; do t=$(basename $f .lcm); ${Java_JAR_EXECUTABLE} tf ${ZIMP_LCM_JAR} | grep -qx zimp/$t.class || { echo missing zimp/$t.class; exit 1; }; done")
set_tests_properties(lcmtypes_jar_has_every_type PROPERTIES LABELS lcmtypes)

zimp_add_test(core_test
  SOURCES
    core/arm_identification_test.cpp
    core/arm_model_test.cpp
    core/arm_modes_test.cpp
    core/config_test.cpp
    core/gaussian_noise_test.cpp
    core/leg_kinematics_test.cpp
    core/spectrum_test.cpp
    core/support_polygon_test.cpp
    core/transfer_function_test.cpp
    core/whole_body_test.cpp
    core/zmp_test.cpp
  LIBS zimp_core LABELS core)

add_subdirectory(common)
add_subdirectory(cmake)

foreach(part recorder sim controller checks replay deploy)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt")
    add_subdirectory(${part})
  endif()
endforeach()

add_subdirectory(cli)
