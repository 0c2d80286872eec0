pickopt_library(energy DEPS pickopt::core PRIVATE_DEPS Ceres::ceres nlohmann_json::nlohmann_json)
