find_package(orocos_kdl REQUIRED)  # Debian liborocos-kdl-dev: recursive Newton-Euler (dynamics.cpp)
pickopt_library(energy DEPS pickopt::core PRIVATE_DEPS Ceres::ceres nlohmann_json::nlohmann_json ${orocos_kdl_LIBRARIES})
target_include_directories(pickopt_energy SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
