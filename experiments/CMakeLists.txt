pickopt_embed_files(${CMAKE_CURRENT_BINARY_DIR}/embedded_descriptors.cpp descriptor_files
  ${CMAKE_CURRENT_SOURCE_DIR}/descriptors/default.yaml)
pickopt_library(experiments
  DEPS pickopt::core pickopt::solvers pickopt::energy pickopt::calibration
       CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt
  PRIVATE_DEPS yaml-cpp)
target_sources(pickopt_experiments PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/embedded_descriptors.cpp)
add_executable(pickopt cli/main.cpp)
target_link_libraries(pickopt PRIVATE pickopt::experiments)
target_compile_definitions(pickopt PRIVATE PICKOPT_VERSION="${PROJECT_VERSION}")
pickopt_warnings(pickopt)
install(TARGETS pickopt EXPORT pickoptTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
