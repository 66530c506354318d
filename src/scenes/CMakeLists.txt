# kolsky_scene(NAME <scene> SOURCES ... MODULES ...): a scene is compiled in
# when every module it uses is built; scene_list.cc then lists it.
set(scene_sources scene.cc scene_list.cc frame.cc cases.cc sweep.cc report.cc)
set(scene_modules kolsky_core kolsky_io)
set(scene_definitions "")
# kolsky calibrate takes its steps from analysis/calibration, a sweep's Rate
# fits its laws from analysis/rate_study.
if(TARGET kolsky_analysis)
  list(APPEND scene_sources calibrate.cc sweep_rate_fits.cc)
  list(APPEND scene_modules kolsky_analysis)
  list(APPEND scene_definitions KOLSKY_HAVE_RATE_FITS=1)
endif()
macro(kolsky_scene)
  cmake_parse_arguments(S "" "NAME" "SOURCES;MODULES" ${ARGN})
  set(_ok TRUE)
  foreach(m IN LISTS S_MODULES)
    if(NOT TARGET kolsky_${m})
      set(_ok FALSE)
    endif()
  endforeach()
  if(_ok)
    list(APPEND scene_sources ${S_SOURCES})
    foreach(m IN LISTS S_MODULES)
      list(APPEND scene_modules kolsky_${m})
    endforeach()
    list(APPEND scene_definitions KOLSKY_HAVE_SCENE_${S_NAME}=1)
    set(KOLSKY_SCENES ${KOLSKY_SCENES} ${S_NAME} CACHE INTERNAL "")
  endif()
endmacro()

set(KOLSKY_SCENES "" CACHE INTERNAL "")
# One line a scene: its name, its sources, the modules it uses.
include(${CMAKE_CURRENT_SOURCE_DIR}/scenes.cmake)

list(REMOVE_DUPLICATES scene_modules)
list(REMOVE_DUPLICATES scene_sources)
kolsky_add_module(NAME scenes SOURCES ${scene_sources} DEPENDS ${scene_modules})
if(TARGET kolsky_scenes)
  target_compile_definitions(kolsky_scenes PRIVATE ${scene_definitions})
  add_dependencies(kolsky_scenes kolsky_version_header)
  # `kolsky report` draws with Python: the first python3 (Debian's in
  # /usr/bin first) that imports numpy, h5py and matplotlib. Without one it
  # still builds; the report then names the Debian package to install.
  find_program(KOLSKY_REPORT_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
  if(NOT KOLSKY_REPORT_PYTHON)
    find_program(KOLSKY_REPORT_PYTHON NAMES python3)
  endif()
  if(KOLSKY_REPORT_PYTHON)
    execute_process(COMMAND ${KOLSKY_REPORT_PYTHON} -c "import numpy, h5py, matplotlib"
                    RESULT_VARIABLE _report_modules OUTPUT_QUIET ERROR_QUIET)
    if(NOT _report_modules EQUAL 0)
      message(STATUS "kolsky report: ${KOLSKY_REPORT_PYTHON} lacks numpy, h5py or matplotlib "
                     "(install python3-numpy python3-h5py python3-matplotlib)")
    endif()
  else()
    set(KOLSKY_REPORT_PYTHON /usr/bin/python3)
    message(STATUS "kolsky report: no python3 found (install python3)")
  endif()
  target_compile_definitions(kolsky_scenes PRIVATE
    KOLSKY_REPORT_PYTHON="${KOLSKY_REPORT_PYTHON}"
    KOLSKY_REPORT_SCRIPT="${CMAKE_SOURCE_DIR}/tools/kolsky_report.py")
  message(STATUS "Kolsky scenes: ${KOLSKY_SCENES}")
else()
  set(KOLSKY_SCENES "" CACHE INTERNAL "")
endif()
