pickopt_library(energy DEPS pickopt::core PRIVATE_DEPS nlohmann_json::nlohmann_json)
