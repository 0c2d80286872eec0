pickopt_library(calibration DEPS pickopt::core PRIVATE_DEPS Ceres::ceres PkgConfig::IPOPT NLopt::nlopt yaml-cpp nlohmann_json::nlohmann_json)
