# cmake -DCASE=NAME -DSOURCE=DIR -DBINARY=DIR [-DEXPECT=TEXT] -P expect_link_rule.cmake
# Configures link_rules/ with ZIMP_CASE=CASE: with EXPECT, the configure must fail saying it;
# without, it must succeed.
cmake_minimum_required(VERSION 3.22)
execute_process(
  COMMAND "${CMAKE_COMMAND}" -S "${SOURCE}/tests/cmake/link_rules" -B "${BINARY}/${CASE}" -DZIMP_CASE=${CASE}
          -DZIMP_SOURCE_DIR=${SOURCE}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(DEFINED EXPECT)
  if(rc EQUAL 0)
    message(FATAL_ERROR "${CASE}: the configure passed; expected it to fail with '${EXPECT}'")
  endif()
  string(FIND "${err}" "${EXPECT}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "${CASE}: the configure failed without '${EXPECT}':\n${err}")
  endif()
elseif(NOT rc EQUAL 0)
  message(FATAL_ERROR "${CASE}: the configure failed:\n${err}")
endif()
