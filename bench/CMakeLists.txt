# Google Benchmark binaries: they print figures; speed targets live here, never in tests.
file(GLOB bench_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${bench_srcs})
  get_filename_component(stem ${src} NAME_WE)
  add_executable(${stem} ${src})
  target_link_libraries(${stem} PRIVATE pickopt::experiments benchmark::benchmark)
  target_compile_definitions(${stem} PRIVATE PICKOPT_SHARED_DATA_DIR="${PICKOPT_SHARED_DATA_DIR}")
  pickopt_warnings(${stem})
endforeach()
