pickopt_library(solvers DEPS pickopt::core nlohmann_json::nlohmann_json)
