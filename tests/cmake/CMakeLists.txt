# The layout's link rules fire: a miniature tree with one forbidden link per case fails its
# configure naming it (cmake/ZimpLinkRules.cmake), and the allowed tree configures.
set(link_rule_cases
  "none|"
  "sim_links_recorder|sim/ target zimp_sim links zimp_recorder of recorder/: sim/ may link only core, common, lcmtypes"
  "sim_links_harness|sim/ target zimp_sim links zimp_replay of replay/: sim/ may link only core, common, lcmtypes"
  "checks_links_recording_engine|checks/ target zimp_checks links zimp_recorder of recorder/: of recorder/, checks/ may link only zimp_log"
  "library_links_cli|controller/ target zimp_controller links zimp_analyze of cli/: cli/ is the top, nothing links it"
  "test_links_cli|tests/ target sim_test links zimp_analyze of cli/: cli/ is the top, nothing links it")
foreach(c ${link_rule_cases})
  string(FIND "${c}" "|" bar)
  string(SUBSTRING "${c}" 0 ${bar} name)
  math(EXPR start "${bar} + 1")
  string(SUBSTRING "${c}" ${start} -1 expect)
  set(args -DCASE=${name} -DSOURCE=${PROJECT_SOURCE_DIR} -DBINARY=${CMAKE_CURRENT_BINARY_DIR}/link_rules)
  if(expect)
    list(APPEND args "-DEXPECT=${expect}")
  endif()
  add_test(NAME link_rules_${name} COMMAND ${CMAKE_COMMAND} ${args} -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_link_rule.cmake)
  set_tests_properties(link_rules_${name} PROPERTIES LABELS cmake)
endforeach()

# The top README's layout table and the link rules say the same.
add_test(NAME readme_layout_matches_link_rules COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/readme_layout.cmake)
set_tests_properties(readme_layout_matches_link_rules PROPERTIES LABELS cmake)
