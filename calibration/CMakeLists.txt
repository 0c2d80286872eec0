pickopt_library(calibration DEPS pickopt::core PRIVATE_DEPS Ceres::ceres PkgConfig::IPOPT NLopt::nlopt yaml-cpp)
