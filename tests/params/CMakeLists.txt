# Parameter-file tests.
# 1. Every file in params/ and examples/ passes `kolsky --validate` (for the
#    scenes this build has).
file(GLOB_RECURSE shipped_prm_files CONFIGURE_DEPENDS
     ${CMAKE_SOURCE_DIR}/params/*.prm ${CMAKE_SOURCE_DIR}/examples/*.prm)
foreach(prm IN LISTS shipped_prm_files)
  file(STRINGS ${prm} scene_line REGEX "^[ \t]*set[ \t]+Scene[ \t]*=")
  string(REGEX REPLACE ".*=[ \t]*([A-Za-z0-9_]+).*" "\\1" scene "${scene_line}")
  if(scene IN_LIST KOLSKY_SCENES)
    file(RELATIVE_PATH name ${CMAKE_SOURCE_DIR} ${prm})
    add_test(NAME params.validate.${name} COMMAND kolsky --validate ${prm})
  endif()
endforeach()

# 2. Bad input: each case is a parameter file (or a good one with --set
#    changes) whose .expected names the exit code 2 and the one-line message.
include(${CMAKE_CURRENT_SOURCE_DIR}/param_tests.cmake)

# 3. The static Brazilian file builds the main job's disc.
if(shpb IN_LIST KOLSKY_SCENES AND brazilian IN_LIST KOLSKY_SCENES)
  add_test(NAME params.same_disc_static_and_main
           COMMAND ${KOLSKY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/same_disc.py
                   ${CMAKE_SOURCE_DIR}/params/shpb-granite-test1.prm
                   ${CMAKE_SOURCE_DIR}/params/brazilian-granite-static.prm)
endif()

# 4. The uniaxial block is of the main job's granite: its particle law,
#    seed, thickness, minerals and grain boundaries.
if(shpb IN_LIST KOLSKY_SCENES AND uniaxial_compression IN_LIST KOLSKY_SCENES)
  add_test(NAME params.same_material_uniaxial_and_main
           COMMAND ${KOLSKY_PYTHON} ${CMAKE_SOURCE_DIR}/tests/params/same_disc.py
                   ${CMAKE_SOURCE_DIR}/params/shpb-granite-test1.prm
                   ${CMAKE_SOURCE_DIR}/params/uniaxial-granite-static.prm
                   "Minerals,Intergranular,Specimen/Thickness,Specimen/Radius mean,Specimen/Radius std,Specimen/Minimum radius,Specimen/Radius ratio,Specimen/Seed")
endif()

# 5. `kolsky bench` refuses counts it cannot honour (too large, signed, zero)
#    with exit 2 and one line, and runs a count in range as asked.
add_test(NAME params.bench_counts_out_of_range
         COMMAND ${KOLSKY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/bench_arguments_test.py $<TARGET_FILE:kolsky>)

# 6. Element maps that are not whole images (a truncated JPEG, bytes no
#    decoder reads) are refused with Kolsky's one line and nothing else.
if(specimen IN_LIST KOLSKY_SCENES)
  add_test(NAME params.truncated_element_map
           COMMAND ${KOLSKY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/truncated_image_test.py $<TARGET_FILE:kolsky>
                   ${CMAKE_SOURCE_DIR}/params/specimen-geomac-maps.prm ${CMAKE_CURRENT_BINARY_DIR}/truncated_image)
endif()

# 5. The shipped sweep files pass `kolsky sweep --validate` (every case through
#    the scene's own --validate).
if(bar_wave IN_LIST KOLSKY_SCENES)
  add_test(NAME params.validate_sweep.sweep-bar-wave-amplitude
           COMMAND kolsky sweep ${CMAKE_SOURCE_DIR}/params/sweep-bar-wave-amplitude.prm --validate)
endif()

# 7. The shipped calibration passes `kolsky calibrate --validate` (its scenes
#    resolved, its entries numeric, each scene through its own --validate).
if(brazilian IN_LIST KOLSKY_SCENES AND uniaxial_compression IN_LIST KOLSKY_SCENES)
  add_test(NAME params.validate_calibrate.calibrate-granite
           COMMAND kolsky calibrate ${CMAKE_SOURCE_DIR}/params/calibrate-granite.prm --validate)
endif()
