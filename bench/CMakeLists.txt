# benchmarks: each bench_*.c becomes an executable
# Benchmarks are not built by default: `cmake --build build --target bench_report` (bench/report.sh does).
file(GLOB STV_BENCHES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.c)
foreach(src ${STV_BENCHES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} EXCLUDE_FROM_ALL ${src})
  target_link_libraries(${name} PRIVATE libstv)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src)
endforeach()
