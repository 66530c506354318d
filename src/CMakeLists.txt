# Modules in dependency order, ground first. KOLSKY_MODULES may name a subset
# (a developer building one module alone); the ones present are built.
set(KOLSKY_ALL_MODULES io core dem fem coupling grains analysis scenes)
set(KOLSKY_MODULES "${KOLSKY_ALL_MODULES}" CACHE STRING "Modules to build (subset of: ${KOLSKY_ALL_MODULES})")
set(KOLSKY_ENABLED_MODULES "" CACHE INTERNAL "")
foreach(module IN LISTS KOLSKY_ALL_MODULES)
  if(module IN_LIST KOLSKY_MODULES AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
    list(APPEND enabled ${module})
  endif()
endforeach()
set(KOLSKY_ENABLED_MODULES "${enabled}" CACHE INTERNAL "")
message(STATUS "Kolsky modules: ${enabled}")

if(TARGET kolsky_scenes)
  add_executable(kolsky main.cc)
  target_link_libraries(kolsky kolsky_scenes)
  kolsky_setup_target(kolsky)
endif()
