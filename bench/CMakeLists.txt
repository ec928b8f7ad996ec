# One Google Benchmark executable per bench/*_bench.cpp.
find_package(benchmark REQUIRED)
file(GLOB CYLPACK_BENCHES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(bench_source ${CYLPACK_BENCHES})
  get_filename_component(bench_name ${bench_source} NAME_WE)
  add_executable(${bench_name} ${bench_source})
  target_link_libraries(${bench_name} PRIVATE cylpack_core benchmark::benchmark_main cylpack_warnings)
endforeach()
# collide_pass: a fixed pass of collide() over a packing's touching pairs, for callgrind counts.
add_executable(collide_pass ${CMAKE_CURRENT_SOURCE_DIR}/collide_pass.cpp)
target_link_libraries(collide_pass PRIVATE cylpack_core cylpack_warnings)
