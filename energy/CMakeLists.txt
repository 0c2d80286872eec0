pickopt_library(energy DEPS pickopt::core)
