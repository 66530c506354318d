# Unit tests per module (GoogleTest), scene tests on parameter files, and the
# parameter-file error tests.
include(GoogleTest)
find_program(KOLSKY_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)

# kolsky_unit_test(NAME <name> SOURCES ... DEPENDS ...): left out, with a
# message, when one of its dependencies is not built.
function(kolsky_unit_test)
  cmake_parse_arguments(T "" "NAME" "SOURCES;DEPENDS" ${ARGN})
  kolsky_missing_targets(missing ${T_DEPENDS})
  if(missing)
    message(STATUS "Unit test ${T_NAME} left out: it needs ${missing}")
    return()
  endif()
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} ${T_DEPENDS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${T_NAME} PRIVATE
    KOLSKY_TEST_DATA_DIR="${CMAKE_SOURCE_DIR}/tests/data")
  kolsky_setup_target(${T_NAME})
  gtest_discover_tests(${T_NAME} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
endfunction()

if(TARGET GTest::gtest)
  foreach(module IN LISTS KOLSKY_ENABLED_MODULES)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/unit/${module}/CMakeLists.txt)
      add_subdirectory(unit/${module})
    endif()
  endforeach()
else()
  message(STATUS "Unit tests left out: they need GoogleTest (install libgtest-dev)")
endif()

# Module subsets configure, leaving out with a message what they cannot build.
add_test(NAME cmake.module_subsets
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cmake/module_subsets.sh ${CMAKE_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/module_subsets)
set_tests_properties(cmake.module_subsets PROPERTIES TIMEOUT 300)

if(TARGET kolsky)
  add_subdirectory(scenes)
  add_subdirectory(params)
endif()
