# Pure math and models, no I/O (no LCM, no MuJoCo, no files): see README.md.
add_library(zimp_core
  src/arm_analysis.cpp
  src/arm_identification.cpp
  src/arm_model.cpp
  src/arm_modes.cpp
  src/config.cpp
  src/config_reader.cpp
  src/fall.cpp
  src/gaussian_noise.cpp
  src/leg_kinematics.cpp
  src/spectrum.cpp
  src/support_polygon.cpp
  src/transfer_function.cpp
  src/whole_body.cpp
  src/zmp.cpp)
target_include_directories(zimp_core PUBLIC include)
target_link_libraries(zimp_core PUBLIC Eigen3::Eigen PRIVATE yaml-cpp::yaml-cpp PkgConfig::FFTW3)
zimp_defaults(zimp_core)
