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
# energy_balance: the total energy of a pour against time (docs/contact_point.md).
add_executable(energy_balance ${CMAKE_CURRENT_SOURCE_DIR}/energy_balance.cpp)
target_link_libraries(energy_balance PRIVATE cylpack_core cylpack_warnings)
add_executable(pair_collisions ${CMAKE_CURRENT_SOURCE_DIR}/pair_collisions.cpp)
target_link_libraries(pair_collisions PRIVATE cylpack_core cylpack_warnings)
