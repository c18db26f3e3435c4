# The `zimp` dispatcher and the helpers every verb shares (exit codes, files, JSON, figures),
# plus the `analyze` verbs over core/. Other folders register their verbs in src/main.cpp.
add_library(zimp_cli_support
  src/configs.cpp
  src/figures.cpp
  src/json_fields.cpp
  src/lcm_url.cpp
  src/verb.cpp)
target_include_directories(zimp_cli_support PUBLIC include)
target_link_libraries(zimp_cli_support PUBLIC zimp_core nlohmann_json::nlohmann_json CLI11::CLI11)
zimp_defaults(zimp_cli_support)

add_library(zimp_analyze src/analyze_arm.cpp src/analyze_zmp.cpp)
target_link_libraries(zimp_analyze PUBLIC zimp_cli_support)
zimp_defaults(zimp_analyze)

add_executable(zimp src/main.cpp)
target_link_libraries(zimp PRIVATE zimp_analyze)
# Verb libraries of the other parts (each defines zimp/<part>/verbs.hpp; see src/main.cpp).
foreach(part recorder sim checks replay deploy)
  if(TARGET zimp_${part}_verbs)
    target_link_libraries(zimp PRIVATE zimp_${part}_verbs)
  endif()
endforeach()
target_compile_definitions(zimp PRIVATE ZIMP_VERSION="${PROJECT_VERSION}")
zimp_defaults(zimp)
