# replay/: the harness that runs node binaries on a private LCM URL with the recorder in process,
# and `zimp session` over it (README.md). Links the recorder, never sim/: it knows the node
# binaries only by their command lines (zimp-sim --describe tells it what a scenario names).
add_library(zimp_replay src/harness.cpp src/session.cpp src/wire.cpp src/node_io.cpp src/feed.cpp src/compare.cpp
  src/node_configs.cpp src/replay.cpp src/resim.cpp src/play.cpp src/report.cpp)
target_include_directories(zimp_replay PUBLIC include)
target_link_libraries(zimp_replay PUBLIC zimp_recorder zimp_common zimp_lcmtypes zimp_lcm_schema PkgConfig::LCM)
# Where `zimp session` finds the node binaries in the build tree (ZIMP_SIM_BIN /
# ZIMP_CONTROLLER_BIN / ZIMP_OBSERVER_BIN override, PATH otherwise).
if(TARGET zimp-sim)
  target_compile_definitions(zimp_replay PRIVATE ZIMP_SIM_BINARY="$<TARGET_FILE:zimp-sim>")
endif()
if(TARGET zimp-controller)
  target_compile_definitions(zimp_replay PRIVATE ZIMP_CONTROLLER_BINARY="$<TARGET_FILE:zimp-controller>")
endif()
if(TARGET zimp-observer)
  target_compile_definitions(zimp_replay PRIVATE ZIMP_OBSERVER_BINARY="$<TARGET_FILE:zimp-observer>")
endif()
zimp_defaults(zimp_replay)

add_library(zimp_replay_verbs src/verb_session.cpp src/verb_replay.cpp)
target_link_libraries(zimp_replay_verbs PUBLIC zimp_replay CLI11::CLI11)
zimp_defaults(zimp_replay_verbs)

# GCC 12 reports -Wmaybe-uninitialized inside <regex> (the std::function in the compiled
# automaton's states) when the sanitizer build changes inlining: a false positive in the library
# header, not in play.cpp, the one file here that compiles a regex.
set_source_files_properties(src/play.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
