# Multi-arm task allocation (issue 12): reach, regions, allocation methods, per-arm sequencing. Depends on core and
# solvers only; experiments/ drives it.
pickopt_library(allocation DEPS pickopt::core pickopt::solvers fmt::fmt PRIVATE_DEPS yaml-cpp)
