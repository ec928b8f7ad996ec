# cylpack: exact DEM of cylindrical particles.
cmake_minimum_required(VERSION 3.25)
project(cylpack VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(CYLPACK_BUILD_TESTS "Build the test suite" ON)
option(CYLPACK_BUILD_BENCH "Build the benchmarks" ON)

find_package(OpenMP REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(PkgConfig REQUIRED)
# zlib compresses the VTK frames' appended binary data (src/io/vtk_writer.cpp).
find_package(ZLIB REQUIRED)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)

add_library(cylpack_warnings INTERFACE)
target_compile_options(cylpack_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                                  -Wno-sign-conversion)

# Every .cpp under src/ except the command's entry point forms the core library;
# physics lives in headers (src/geometry, src/contact, src/model) and needs no listing.
file(GLOB_RECURSE CYLPACK_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*.cpp)
list(REMOVE_ITEM CYLPACK_SOURCES ${PROJECT_SOURCE_DIR}/src/cli/main.cpp)
# The source revision, regenerated at every build (rewritten only when it changes): summary.json
# and `cylpack --version` say which commit made a run.
find_package(Git QUIET)
set(CYLPACK_REVISION_FILE ${PROJECT_BINARY_DIR}/generated/source_revision.cpp)
add_custom_target(cylpack_source_revision
  COMMAND ${CMAKE_COMMAND} -DGIT=${GIT_EXECUTABLE} -DSOURCE=${PROJECT_SOURCE_DIR}
          -DOUT=${CYLPACK_REVISION_FILE} -P ${PROJECT_SOURCE_DIR}/cmake/source_revision.cmake
  BYPRODUCTS ${CYLPACK_REVISION_FILE}
  COMMENT "source revision")
add_library(cylpack_core STATIC ${CYLPACK_SOURCES} ${CYLPACK_REVISION_FILE})
add_dependencies(cylpack_core cylpack_source_revision)
target_include_directories(cylpack_core PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(cylpack_core PUBLIC OpenMP::OpenMP_CXX CLI11::CLI11 nlohmann_json::nlohmann_json
                                          PkgConfig::TOMLPP PRIVATE ZLIB::ZLIB cylpack_warnings)
target_compile_definitions(cylpack_core PUBLIC CYLPACK_VERSION="${PROJECT_VERSION}")
# sqrt without the errno check: every std::sqrt becomes one sqrtsd instead of sqrtsd, a compare
# and a branch to the libm call that would set errno for a negative argument. The results are the
# same bits (sqrt is correctly rounded either way; nothing reads errno), in fewer instructions per
# step (bench/README.md, "sqrt without errno"). No other floating-point licence is taken.
target_compile_options(cylpack_core PUBLIC -fno-math-errno)
# AVX2 encodings where the build machine runs them (x86-64 with GCC or Clang; the README's build
# is on the machine that runs it): three-operand instructions and wider moves, which make a step
# of a settled bed faster (bench/README.md, "AVX2 encodings"). The arithmetic is the same IEEE
# operations in the same order, so the same bits as the portable build (a 400-particle pour and
# the default pour byte for byte); -ffp-contract=off keeps it so should FMA ever be enabled
# (fused multiply-adds round once, and would change them). CYLPACK_AVX2=OFF builds a binary that
# runs on any x86-64; ON forces it.
set(CYLPACK_AVX2 AUTO CACHE STRING "Compile for AVX2: AUTO (where the build machine has it), ON, OFF")
set_property(CACHE CYLPACK_AVX2 PROPERTY STRINGS AUTO ON OFF)
set(cylpack_use_avx2 OFF)
if(CYLPACK_AVX2 STREQUAL "AUTO")
  if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$" AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    include(CheckCXXSourceRuns)
    set(CMAKE_REQUIRED_FLAGS "-mavx2")
    check_cxx_source_runs("int main() { __builtin_cpu_init(); return __builtin_cpu_supports(\"avx2\") ? 0 : 1; }"
                          CYLPACK_HOST_HAS_AVX2)
    unset(CMAKE_REQUIRED_FLAGS)
    if(CYLPACK_HOST_HAS_AVX2)
      set(cylpack_use_avx2 ON)
    endif()
  endif()
elseif(CYLPACK_AVX2)
  set(cylpack_use_avx2 ON)
endif()
if(cylpack_use_avx2)
  target_compile_options(cylpack_core PUBLIC -mavx2 -ffp-contract=off)
endif()
message(STATUS "cylpack: AVX2 ${cylpack_use_avx2} (CYLPACK_AVX2=${CYLPACK_AVX2})")
# `cylpack report` and `cylpack sweep` run the Python scripts in tools/; the source tree is the
# last place they look for them.
target_compile_definitions(cylpack_core PRIVATE CYLPACK_TOOLS_DIR="${PROJECT_SOURCE_DIR}/tools")

add_executable(cylpack ${PROJECT_SOURCE_DIR}/src/cli/main.cpp)
target_link_libraries(cylpack PRIVATE cylpack_core cylpack_warnings)
install(TARGETS cylpack RUNTIME DESTINATION bin)
install(FILES ${PROJECT_SOURCE_DIR}/tools/report.py ${PROJECT_SOURCE_DIR}/tools/render_bed.py
              ${PROJECT_SOURCE_DIR}/tools/sweep_report.py ${PROJECT_SOURCE_DIR}/tools/sweep_cases.py
              DESTINATION share/cylpack/tools)
install(FILES ${PROJECT_SOURCE_DIR}/data/zou_yu_1996.py DESTINATION share/cylpack/data)

if(CYLPACK_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CYLPACK_BUILD_BENCH)
  add_subdirectory(bench)
endif()
