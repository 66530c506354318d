cmake_minimum_required(VERSION 3.16)

# Release unless asked otherwise: deal.II's own initialisation would pick
# Debug (-O0, every assertion), some fifty times slower.
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type (Release or Debug)" FORCE)
endif()

# deal.II sets the compiler and its flags; it must be found before project().
find_package(deal.II 9.4 REQUIRED HINTS ${DEAL_II_DIR} $ENV{DEAL_II_DIR} /usr/share/cmake/deal.II)
deal_ii_initialize_cached_variables()

project(kolsky VERSION 0.1.0 LANGUAGES CXX)
message(STATUS "Kolsky build type: ${CMAKE_BUILD_TYPE}")
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(OpenMP REQUIRED)
find_package(GTest REQUIRED)

# HDF5: use the same flavour deal.II was linked against, so that one process
# never carries two HDF5 libraries.
include(cmake/KolskyHDF5.cmake)

# The git revision goes into every run.h5; it is refreshed at each build.
add_custom_target(kolsky_version_header
  COMMAND ${CMAKE_COMMAND}
          -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
          -DOUTPUT=${CMAKE_BINARY_DIR}/generated/kolsky/version.h
          -DVERSION=${PROJECT_VERSION}
          -P ${CMAKE_SOURCE_DIR}/cmake/KolskyVersion.cmake
  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/kolsky/version.h
  COMMENT "Recording the git revision")

# kolsky_add_module(NAME <module> SOURCES ... [DEPENDS ...])
# One static library a module, include/kolsky/<module> mirrored by src/<module>.
# A module whose kolsky_* dependencies are not all built is left out.
function(kolsky_add_module)
  cmake_parse_arguments(M "" "NAME" "SOURCES;DEPENDS" ${ARGN})
  foreach(dep IN LISTS M_DEPENDS)
    if(dep MATCHES "^kolsky_" AND NOT TARGET ${dep})
      message(STATUS "Module ${M_NAME} left out: it needs ${dep}")
      return()
    endif()
  endforeach()
  add_library(kolsky_${M_NAME} STATIC ${M_SOURCES})
  target_include_directories(kolsky_${M_NAME} PUBLIC
    ${CMAKE_SOURCE_DIR}/include ${CMAKE_BINARY_DIR}/generated)
  target_link_libraries(kolsky_${M_NAME} ${M_DEPENDS})
  kolsky_setup_target(kolsky_${M_NAME})
endfunction()

# Our warnings on our code; deal.II's flags and libraries.
function(kolsky_setup_target target)
  deal_ii_setup_target(${target})
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
  target_link_libraries(${target} OpenMP::OpenMP_CXX)
endfunction()

add_subdirectory(src)

enable_testing()
add_subdirectory(tests)
