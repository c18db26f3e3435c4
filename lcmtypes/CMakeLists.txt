# The wire schema. C++ headers and the Java jar are generated at build time by lcm-gen.
file(GLOB ZIMP_LCM_FILES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.lcm")
set(gen_dir "${CMAKE_CURRENT_BINARY_DIR}/cpp")
set(ZIMP_LCM_HEADERS "")
foreach(f ${ZIMP_LCM_FILES})
  get_filename_component(type ${f} NAME_WE)
  list(APPEND ZIMP_LCM_HEADERS "${gen_dir}/zimp/${type}.hpp")
endforeach()

add_custom_command(
  OUTPUT ${ZIMP_LCM_HEADERS}
  COMMAND ${CMAKE_COMMAND} -E make_directory "${gen_dir}"
  COMMAND ${LCM_GEN} --cpp --cpp-hpath "${gen_dir}" ${ZIMP_LCM_FILES}
  DEPENDS ${ZIMP_LCM_FILES}
  COMMENT "lcm-gen: C++ types of package zimp")
add_custom_target(zimp_lcmtypes_cpp DEPENDS ${ZIMP_LCM_HEADERS})

add_library(zimp_lcmtypes INTERFACE)
add_dependencies(zimp_lcmtypes zimp_lcmtypes_cpp)
# SYSTEM: generated code is not held to our warning flags.
target_include_directories(zimp_lcmtypes SYSTEM INTERFACE "${gen_dir}")
target_include_directories(zimp_lcmtypes INTERFACE "${CMAKE_CURRENT_SOURCE_DIR}/include")
target_link_libraries(zimp_lcmtypes INTERFACE PkgConfig::LCM)

# The .lcm texts compiled in: a count-safe decode (safe_decode.hpp) and `zimp log export` walk
# every field of every type from the schema itself.
set(embedded_lcm "${CMAKE_CURRENT_BINARY_DIR}/embedded_lcm.cpp")
add_custom_command(OUTPUT "${embedded_lcm}"
  COMMAND ${CMAKE_COMMAND} -DDIR=${CMAKE_CURRENT_SOURCE_DIR} -DOUT=${embedded_lcm} -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_lcm.cmake
  DEPENDS ${ZIMP_LCM_FILES} embed_lcm.cmake
  COMMENT "embedding lcmtypes/*.lcm")
add_library(zimp_lcm_schema "${embedded_lcm}" src/lcm_schema.cpp)
target_link_libraries(zimp_lcm_schema PUBLIC zimp_lcmtypes)
zimp_defaults(zimp_lcm_schema)

# Java jar so that lcm-spy decodes every channel (see README.md).
if(Java_FOUND AND LCM_JAR)
  set(java_dir "${CMAKE_CURRENT_BINARY_DIR}/java")
  set(ZIMP_LCM_JAR "${CMAKE_CURRENT_BINARY_DIR}/zimp_lcmtypes.jar" CACHE INTERNAL "")
  add_custom_command(
    OUTPUT "${ZIMP_LCM_JAR}"
    COMMAND ${CMAKE_COMMAND} -E rm -rf "${java_dir}"
    COMMAND ${CMAKE_COMMAND} -E make_directory "${java_dir}/src" "${java_dir}/classes"
    COMMAND ${LCM_GEN} --java --jpath "${java_dir}/src" ${ZIMP_LCM_FILES}
    COMMAND sh -c "${Java_JAVAC_EXECUTABLE} -nowarn -cp ${LCM_JAR} -d ${java_dir}/classes ${java_dir}/src/zimp/*.java"
    COMMAND ${Java_JAR_EXECUTABLE} cf "${ZIMP_LCM_JAR}" -C "${java_dir}/classes" .
    DEPENDS ${ZIMP_LCM_FILES}
    COMMENT "lcm-gen + javac: zimp_lcmtypes.jar for lcm-spy")
  add_custom_target(zimp_lcmtypes_jar ALL DEPENDS "${ZIMP_LCM_JAR}")
else()
  message(FATAL_ERROR "A JDK and liblcm-java are needed for the lcm-spy jar (scripts/bootstrap installs them)")
endif()
