# One line a scene test: kolsky_scene_test(NAME <test> SCENE <scene>)
kolsky_scene_test(NAME analyze_shpb_synthetic SCENE analyze_shpb)
kolsky_scene_test(NAME analyze_shpb_lab SCENE analyze_shpb)
kolsky_scene_test(NAME analyze_shpb_cylinder SCENE analyze_shpb PRM ${CMAKE_SOURCE_DIR}/examples/lab-record/lab-record.prm)
kolsky_scene_test(NAME analyze_shpb_lab_dispersion SCENE analyze_shpb PRM ${CMAKE_CURRENT_SOURCE_DIR}/analyze_shpb_lab.prm)
kolsky_scene_test(NAME dem_lattice_compression SCENE dem_lattice)
kolsky_scene_test(NAME dem_lattice_tension SCENE dem_lattice)
kolsky_scene_test(NAME bar_wave_fem1d SCENE bar_wave)
kolsky_scene_test(NAME bar_wave_axisymmetric SCENE bar_wave)
kolsky_scene_test(NAME bar_wave_striker SCENE bar_wave)
kolsky_scene_test(NAME bar_wave_unstable_dt SCENE bar_wave)
kolsky_scene_test(NAME bar_wave_noisy_table SCENE bar_wave)
kolsky_scene_test(NAME bar_wave_particles SCENE bar_wave)
kolsky_scene_test(NAME bar_wave_particles_rounded SCENE bar_wave PRM ${CMAKE_CURRENT_SOURCE_DIR}/bar_wave_particles.prm)
kolsky_scene_test(NAME specimen_synthetic SCENE specimen)
kolsky_scene_test(NAME specimen_geomac SCENE specimen)
kolsky_scene_test(NAME specimen_no_parameters SCENE specimen)
kolsky_scene_test(NAME specimen_bad_image SCENE specimen)
kolsky_scene_test(NAME brazilian_static SCENE brazilian)
kolsky_scene_test(NAME shpb_bars_in_contact SCENE shpb)
kolsky_scene_test(NAME shpb_elastic_disc SCENE shpb)
kolsky_scene_test(NAME shpb_flattened SCENE shpb)
kolsky_scene_test(NAME shpb_splitting SCENE shpb)
kolsky_scene_test(NAME shpb_particle_bars SCENE shpb)
kolsky_scene_test(NAME shpb_particle_bars_in_contact SCENE shpb)
kolsky_scene_test(NAME shpb_energy_guard_spares_the_first_contacts SCENE shpb PRM ${CMAKE_CURRENT_SOURCE_DIR}/shpb_flattened.prm)
kolsky_scene_test(NAME shpb_fem2d_faces_bend SCENE shpb PRM ${CMAKE_CURRENT_SOURCE_DIR}/shpb_splitting.prm)
kolsky_scene_test(NAME uniaxial_compression SCENE uniaxial_compression)

# kolsky report: every figure a run and a rate sweep support (shpb_splitting
# with snapshots, two amplitudes; a fits.json written by the test), a bar
# sweep's changing keys, the page's links, and folders it refuses.
if(shpb IN_LIST KOLSKY_SCENES AND bar_wave IN_LIST KOLSKY_SCENES)
  add_test(NAME scene.report_of_a_run_and_of_sweeps
    COMMAND ${KOLSKY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/report_test.py $<TARGET_FILE:kolsky>
            ${CMAKE_CURRENT_SOURCE_DIR}/shpb_splitting.prm ${CMAKE_CURRENT_SOURCE_DIR}/sweep_bar.prm
            ${CMAKE_SOURCE_DIR}/tools/kolsky_report.py ${CMAKE_CURRENT_BINARY_DIR}/report)
  set_tests_properties(scene.report_of_a_run_and_of_sweeps PROPERTIES TIMEOUT 600)
endif()
# kolsky report on analyze-shpb results: the waves, the faces' forces, and a
# cylinder's stress-strain curves or a disc's stress over time.
if(analyze_shpb IN_LIST KOLSKY_SCENES)
  add_test(NAME scene.report_of_analyze_shpb
    COMMAND ${KOLSKY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/report_analyze_test.py $<TARGET_FILE:kolsky>
            ${CMAKE_SOURCE_DIR}/examples/lab-record/lab-record.prm ${CMAKE_CURRENT_SOURCE_DIR}/analyze_shpb_lab.prm
            ${CMAKE_CURRENT_BINARY_DIR}/report_analyze)
  set_tests_properties(scene.report_of_analyze_shpb PROPERTIES TIMEOUT 300)
endif()
# The dispersion correction of analyze-shpb against the axisymmetric FE bar
# (not the propagator it inverts): one surface gauge's signal carried 0.4 m
# to a second's, and with the radial factors to the section's mean strain
# there (dispersion_fe_check_test.py).
if(analyze_shpb IN_LIST KOLSKY_SCENES AND bar_wave IN_LIST KOLSKY_SCENES)
  add_test(NAME scene.dispersion_correction_against_the_axisymmetric_bar
    COMMAND ${KOLSKY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/dispersion_fe_check_test.py $<TARGET_FILE:kolsky>
            ${CMAKE_CURRENT_SOURCE_DIR}/dispersion_fe_check.prm ${CMAKE_CURRENT_BINARY_DIR}/dispersion_fe_check)
  set_tests_properties(scene.dispersion_correction_against_the_axisymmetric_bar PROPERTIES TIMEOUT 120)
endif()
