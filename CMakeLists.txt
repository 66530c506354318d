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

find_package(OpenMP REQUIRED)
# The other libraries are each needed by some modules only: a module whose
# library is missing is left out (kolsky_add_module says which and why), and
# the rest still builds.
find_package(Eigen3 3.3 QUIET NO_MODULE)
find_package(OpenCV QUIET COMPONENTS core imgproc imgcodecs)
if(OpenCV_FOUND)
  add_library(kolsky::opencv INTERFACE IMPORTED)
  set_target_properties(kolsky::opencv PROPERTIES
    INTERFACE_LINK_LIBRARIES "${OpenCV_LIBS}"
    INTERFACE_INCLUDE_DIRECTORIES "${OpenCV_INCLUDE_DIRS}")
endif()
find_package(GTest QUIET)

# HDF5: use the same flavour deal.II was linked against, so that one process
# never carries two HDF5 libraries.
include(cmake/KolskyHDF5.cmake)

# The Debian package that provides each external target a module may need.
set(KOLSKY_PACKAGE_OF_Eigen3::Eigen libeigen3-dev)
set(KOLSKY_PACKAGE_OF_kolsky::opencv libopencv-dev)
set(KOLSKY_PACKAGE_OF_kolsky::hdf5 libhdf5-dev)
set(KOLSKY_PACKAGE_OF_GTest::gtest libgtest-dev)

# The git revision goes into every run.h5; it is refreshed at each build.
add_custom_target(kolsky_version_header
  COMMAND ${CMAKE_COMMAND}
          -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
          -DOUTPUT=${CMAKE_BINARY_DIR}/generated/kolsky/version.h
          -DVERSION=${PROJECT_VERSION}
          -P ${CMAKE_SOURCE_DIR}/cmake/KolskyVersion.cmake
  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/kolsky/version.h
  COMMENT "Recording the git revision")

# kolsky_missing_targets(<out-variable> <target>...): the targets of the list
# that do not exist, each said as a user would fix it (a module to add to
# KOLSKY_MODULES, or a Debian package to install).
function(kolsky_missing_targets out)
  set(missing "")
  foreach(dep IN LISTS ARGN)
    if(NOT TARGET ${dep})
      if(dep MATCHES "^kolsky_(.*)$" AND CMAKE_MATCH_1 IN_LIST KOLSKY_MODULES)
        list(APPEND missing "module ${CMAKE_MATCH_1} (left out itself)")
      elseif(dep MATCHES "^kolsky_(.*)$")
        list(APPEND missing "module ${CMAKE_MATCH_1} (add it to KOLSKY_MODULES)")
      elseif(DEFINED KOLSKY_PACKAGE_OF_${dep})
        list(APPEND missing "${dep} (install ${KOLSKY_PACKAGE_OF_${dep}})")
      else()
        list(APPEND missing "${dep}")
      endif()
    endif()
  endforeach()
  string(REPLACE ";" ", " missing "${missing}")
  set(${out} "${missing}" PARENT_SCOPE)
endfunction()

# kolsky_add_module(NAME <module> SOURCES ... [DEPENDS ...])
# One static library a module, include/kolsky/<module> mirrored by src/<module>.
# Every dependency is a target; a module one of whose dependencies is not built
# (a module missing from KOLSKY_MODULES or left out itself, a library not
# installed) is left out with one message naming them.
function(kolsky_add_module)
  cmake_parse_arguments(M "" "NAME" "SOURCES;DEPENDS" ${ARGN})
  kolsky_missing_targets(missing ${M_DEPENDS})
  if(missing)
    message(STATUS "Module ${M_NAME} left out: it needs ${missing}")
    return()
  endif()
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
