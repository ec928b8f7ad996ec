# One GoogleTest executable per tests/*_test.cpp; support code shared by tests lives in tests/support/.
find_package(GTest REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FCL REQUIRED IMPORTED_TARGET fcl)
include(GoogleTest)

file(GLOB CYLPACK_TEST_SUPPORT CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
add_library(cylpack_test_support STATIC ${CYLPACK_TEST_SUPPORT} ${CMAKE_CURRENT_SOURCE_DIR}/support/empty.cpp)
target_include_directories(cylpack_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# zlib: the VTK reader of support/vtk_xml_reader.* inflates the appended binary data itself.
target_link_libraries(cylpack_test_support PUBLIC cylpack_core PkgConfig::FCL GTest::gtest ZLIB::ZLIB)

file(GLOB CYLPACK_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(test_source ${CYLPACK_TESTS})
  get_filename_component(test_name ${test_source} NAME_WE)
  add_executable(${test_name} ${test_source})
  target_link_libraries(${test_name} PRIVATE cylpack_test_support GTest::gtest_main cylpack_warnings)
  target_compile_definitions(${test_name} PRIVATE CYLPACK_BINARY="$<TARGET_FILE:cylpack>"
                                                  CYLPACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(${test_name} cylpack)
  # Passive OpenMP waiting: ctest runs two multi-threaded tests at once on two cores, and spinning
  # workers then slow both many times over (the results are the same either way).
  gtest_discover_tests(${test_name} DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "OMP_WAIT_POLICY=passive")
endforeach()

# The analysis scripts of tools/: one unittest file per script, tests/tools/test_*.py.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
file(GLOB CYLPACK_TOOL_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_*.py)
foreach(test_script ${CYLPACK_TOOL_TESTS})
  get_filename_component(test_name ${test_script} NAME_WE)
  add_test(NAME tools.${test_name} COMMAND ${Python3_EXECUTABLE} ${test_script})
  set_tests_properties(tools.${test_name} PROPERTIES ENVIRONMENT "CYLPACK_BINARY=$<TARGET_FILE:cylpack>;OMP_WAIT_POLICY=passive")
endforeach()
