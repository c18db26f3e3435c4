# Live control (README.md): the state estimator and the safety supervisor the bridge runs.
add_library(zimp_deploy_estimator src/state_estimator.cpp)
target_include_directories(zimp_deploy_estimator PUBLIC include)
target_link_libraries(zimp_deploy_estimator PUBLIC zimp_common zimp_lcmtypes)
zimp_defaults(zimp_deploy_estimator)

add_library(zimp_deploy_supervisor src/supervisor.cpp)
target_include_directories(zimp_deploy_supervisor PUBLIC include)
target_link_libraries(zimp_deploy_supervisor PUBLIC zimp_common zimp_lcmtypes)
zimp_defaults(zimp_deploy_supervisor)

# One bridge tick (estimator and supervisor) and the robot links; the zimp-bridge shell.
add_library(zimp_deploy_bridge src/bridge.cpp src/sim_link.cpp src/unitree_low_level.cpp)
target_include_directories(zimp_deploy_bridge PUBLIC include)
target_link_libraries(zimp_deploy_bridge PUBLIC zimp_deploy_estimator zimp_deploy_supervisor zimp_common zimp_lcmtypes
  zimp_lcm_schema PkgConfig::LCM)
zimp_defaults(zimp_deploy_bridge)

# The Unitree legacy SDK (README.md "The Unitree link"): not a Debian package; built in only when
# given, -DZIMP_UNITREE_SDK_DIR=/path/to/unitree_legged_sdk (its include/ and lib/).
set(ZIMP_UNITREE_SDK_DIR "" CACHE PATH "the Unitree legacy SDK (unitree_legged_sdk, v3.2 to v3.3.x) for zimp-bridge --link unitree")
if(ZIMP_UNITREE_SDK_DIR)
  find_path(ZIMP_UNITREE_SDK_INCLUDE unitree_legged_sdk/unitree_legged_sdk.h PATHS ${ZIMP_UNITREE_SDK_DIR}/include NO_DEFAULT_PATH)
  if(CMAKE_SYSTEM_PROCESSOR MATCHES "aarch64|arm64")
    set(zimp_unitree_lib_names unitree_legged_sdk_arm64 unitree_legged_sdk)
  else()
    set(zimp_unitree_lib_names unitree_legged_sdk_amd64 unitree_legged_sdk)
  endif()
  find_library(ZIMP_UNITREE_SDK_LIBRARY NAMES ${zimp_unitree_lib_names} PATHS ${ZIMP_UNITREE_SDK_DIR}/lib NO_DEFAULT_PATH)
  if(NOT ZIMP_UNITREE_SDK_INCLUDE OR NOT ZIMP_UNITREE_SDK_LIBRARY)
    message(FATAL_ERROR "ZIMP_UNITREE_SDK_DIR=${ZIMP_UNITREE_SDK_DIR}: no include/unitree_legged_sdk/unitree_legged_sdk.h or lib/lib${zimp_unitree_lib_names}.so there")
  endif()
  add_library(zimp_deploy_unitree src/unitree_link.cpp)
  target_include_directories(zimp_deploy_unitree PUBLIC include SYSTEM PRIVATE ${ZIMP_UNITREE_SDK_INCLUDE})
  target_link_libraries(zimp_deploy_unitree PUBLIC zimp_deploy_bridge PRIVATE ${ZIMP_UNITREE_SDK_LIBRARY} lcm pthread)
  target_compile_definitions(zimp_deploy_unitree PUBLIC ZIMP_HAVE_UNITREE_SDK=1)
  zimp_defaults(zimp_deploy_unitree)
endif()

# zimp-bridge --replay: a live log's ticks through bridge_tick again, compared (replay/'s comparison).
add_library(zimp_deploy_bridge_replay src/bridge_replay.cpp)
target_include_directories(zimp_deploy_bridge_replay PUBLIC include)
target_link_libraries(zimp_deploy_bridge_replay PUBLIC zimp_deploy_bridge zimp_replay)
zimp_defaults(zimp_deploy_bridge_replay)

add_executable(zimp-bridge apps/zimp_bridge_main.cpp)
target_link_libraries(zimp-bridge PRIVATE zimp_deploy_bridge zimp_deploy_bridge_replay zimp_replay CLI11::CLI11)
if(TARGET zimp_deploy_unitree)
  target_link_libraries(zimp-bridge PRIVATE zimp_deploy_unitree)
endif()
zimp_defaults(zimp-bridge)
if(TARGET zimp-sim)
  add_dependencies(zimp-bridge zimp-sim)  # the sim link starts it
endif()

# The promotion gate (README.md "Promotion"): hashing, the record, matching; `zimp promote` runs
# the golden suite and a campaign as `zimp` children; `zimp live`'s checks and its session.
add_library(zimp_deploy_promotion src/promotion.cpp src/promote.cpp src/live.cpp src/live_session.cpp)
target_include_directories(zimp_deploy_promotion PUBLIC include)
target_link_libraries(zimp_deploy_promotion PUBLIC zimp_common zimp_controller nlohmann_json::nlohmann_json
  PRIVATE zimp_deploy_bridge zimp_controller_config zimp_replay yaml-cpp::yaml-cpp)
target_compile_definitions(zimp_deploy_promotion PRIVATE ZIMP_BRIDGE_BINARY="$<TARGET_FILE:zimp-bridge>")
zimp_defaults(zimp_deploy_promotion)

# deploy/'s `zimp` verbs (promote, live, operator): options and printing over zimp_deploy_promotion and
# the operator console.
add_library(zimp_deploy_operator src/operator_console.cpp)
target_include_directories(zimp_deploy_operator PUBLIC include)
target_link_libraries(zimp_deploy_operator PUBLIC Eigen3::Eigen zimp_lcmtypes)
zimp_defaults(zimp_deploy_operator)

add_library(zimp_deploy_verbs src/verbs.cpp src/operator_verb.cpp)
target_include_directories(zimp_deploy_verbs PUBLIC include)
target_link_libraries(zimp_deploy_verbs PUBLIC zimp_deploy_promotion PRIVATE zimp_deploy_operator zimp_replay zimp_common
  zimp_lcm_schema PkgConfig::LCM CLI11::CLI11)
zimp_defaults(zimp_deploy_verbs)
add_dependencies(zimp_deploy_verbs zimp-bridge)  # zimp live starts it
