# Every external dependency, found once. scripts/bootstrap installs all of them from Debian.
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.9 REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
include(GoogleTest)

pkg_check_modules(LCM REQUIRED IMPORTED_TARGET lcm)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
find_package(mujoco REQUIRED)
find_package(octomap REQUIRED)

find_program(LCM_GEN lcm-gen REQUIRED)
find_package(Java 11 COMPONENTS Development)
find_file(LCM_JAR lcm.jar PATHS /usr/share/java NO_DEFAULT_PATH)
find_program(GNUPLOT gnuplot)

# yaml-cpp 0.7 on Debian exports a plain `yaml-cpp` target; give it the namespaced name too.
if(TARGET yaml-cpp AND NOT TARGET yaml-cpp::yaml-cpp)
  add_library(yaml-cpp::yaml-cpp ALIAS yaml-cpp)
endif()
