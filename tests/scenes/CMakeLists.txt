# Scene regression tests: a parameter file plus the numbers its summary must
# reach (from theory or an independent reference), checked by check_scene.py.
# kolsky_scene_test(NAME <test> SCENE <scene> [PRM <file>] [TIMEOUT s] [PREFIX p])
# runs <PRM, default <NAME>.prm> and checks <NAME>.expected, both beside the
# CMakeLists.txt that calls it; the test is called <PREFIX, default scene>.<NAME>.
function(kolsky_scene_test)
  cmake_parse_arguments(T "" "NAME;SCENE;PRM;TIMEOUT;PREFIX" "" ${ARGN})
  if(NOT T_PREFIX)
    set(T_PREFIX scene)
  endif()
  if(NOT T_SCENE IN_LIST KOLSKY_SCENES)
    return()
  endif()
  if(NOT T_PRM)
    set(T_PRM ${CMAKE_CURRENT_SOURCE_DIR}/${T_NAME}.prm)
  endif()
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 900)
  endif()
  add_test(NAME ${T_PREFIX}.${T_NAME}
    COMMAND ${KOLSKY_PYTHON} ${CMAKE_SOURCE_DIR}/tests/scenes/check_scene.py
            $<TARGET_FILE:kolsky> ${T_PRM} ${CMAKE_CURRENT_SOURCE_DIR}/${T_NAME}.expected
            ${CMAKE_CURRENT_BINARY_DIR}/${T_NAME})
  set_tests_properties(${T_PREFIX}.${T_NAME} PROPERTIES TIMEOUT ${T_TIMEOUT})
endfunction()

include(${CMAKE_CURRENT_SOURCE_DIR}/scene_tests.cmake)

# A running scene killed with SIGKILL leaves a readable run.h5.
if(dem_lattice IN_LIST KOLSKY_SCENES)
  add_test(NAME scene.killed_run_keeps_its_results
    COMMAND ${KOLSKY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/kill_test.py $<TARGET_FILE:kolsky>
            ${CMAKE_CURRENT_SOURCE_DIR}/kill_dem_lattice.prm ${CMAKE_CURRENT_BINARY_DIR}/killed)
  set_tests_properties(scene.killed_run_keeps_its_results PROPERTIES TIMEOUT 400)
endif()

# A saved specimen loaded by the shpb scene is the one it builds; a loaded
# disc is cut at its flats.
if(shpb IN_LIST KOLSKY_SCENES AND specimen IN_LIST KOLSKY_SCENES)
  add_test(NAME scene.specimen_file_round_trip
    COMMAND ${KOLSKY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/specimen_file_test.py $<TARGET_FILE:kolsky>
            ${CMAKE_CURRENT_SOURCE_DIR}/shpb_splitting.prm ${CMAKE_CURRENT_BINARY_DIR}/specimen_file)
  set_tests_properties(scene.specimen_file_round_trip PROPERTIES TIMEOUT 600)
endif()

# A run stopped by SIGINT keeps the crack log of the bonds broken so far.
if(brazilian IN_LIST KOLSKY_SCENES)
  add_test(NAME scene.interrupted_run_keeps_its_cracks
    COMMAND ${KOLSKY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/interrupt_test.py $<TARGET_FILE:kolsky>
            ${CMAKE_CURRENT_SOURCE_DIR}/brazilian_static.prm brazilian cracks_tension,cracks_shear
            ${CMAKE_CURRENT_BINARY_DIR}/interrupted)
  set_tests_properties(scene.interrupted_run_keeps_its_cracks PROPERTIES TIMEOUT 400)
  # A closed terminal (SIGHUP) ends a run as SIGTERM does: exit 3, a summary
  # that names the signal, the cracks so far.
  add_test(NAME scene.sighup_ends_a_run_with_its_summary
    COMMAND ${KOLSKY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/interrupt_test.py $<TARGET_FILE:kolsky>
            ${CMAKE_CURRENT_SOURCE_DIR}/brazilian_static.prm brazilian cracks_tension,cracks_shear
            ${CMAKE_CURRENT_BINARY_DIR}/hangup SIGHUP)
  set_tests_properties(scene.sighup_ends_a_run_with_its_summary PROPERTIES TIMEOUT 400)
endif()

# A stop asked for while the specimen is packed is heeded within a second.
if(specimen IN_LIST KOLSKY_SCENES)
  add_test(NAME scene.packing_heeds_sigint
    COMMAND ${KOLSKY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/packing_interrupt_test.py $<TARGET_FILE:kolsky>
            ${CMAKE_CURRENT_SOURCE_DIR}/specimen_synthetic.prm ${CMAKE_CURRENT_BINARY_DIR}/packing_interrupted)
  set_tests_properties(scene.packing_heeds_sigint PROPERTIES TIMEOUT 120)
endif()

# ... and while the model is built: the particles placed, their neighbours
# searched, the contact list filled, the bonds made (finding 12).
if(dem_lattice IN_LIST KOLSKY_SCENES)
  add_test(NAME scene.model_building_heeds_sigterm
    COMMAND ${KOLSKY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/build_interrupt_test.py $<TARGET_FILE:kolsky>
            ${CMAKE_CURRENT_SOURCE_DIR}/kill_dem_lattice.prm ${CMAKE_CURRENT_BINARY_DIR}/build_interrupted)
  set_tests_properties(scene.model_building_heeds_sigterm PROPERTIES TIMEOUT 180)
endif()

# A run shows its progress on stderr, a line at a time when stderr is not a
# terminal, and nothing with --quiet.
if(bar_wave IN_LIST KOLSKY_SCENES)
  add_test(NAME scene.progress_line
    COMMAND ${KOLSKY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/progress_test.py $<TARGET_FILE:kolsky>
            ${CMAKE_CURRENT_SOURCE_DIR}/bar_wave_fem1d.prm bar_wave ${CMAKE_CURRENT_BINARY_DIR}/progress)
  set_tests_properties(scene.progress_line PROPERTIES TIMEOUT 300)
endif()

# A results folder belongs to one run at a time, is cleared of (or refused
# for) an earlier run's files as Output/If folder holds a run says, holds a
# readable run.h5 whenever its run is killed, and `kolsky csv` says when its
# run.h5 is live.
if(dem_lattice IN_LIST KOLSKY_SCENES AND analyze_shpb IN_LIST KOLSKY_SCENES)
  foreach(case_and_name IN ITEMS busy:second_run_refuses_a_busy_folder
                                 reused:reused_folder_is_cleared_or_refused
                                 early_kill:run_killed_at_start_leaves_a_readable_run_h5
                                 live_csv:csv_of_a_live_run_names_the_lock)
    string(REPLACE ":" ";" parts ${case_and_name})
    list(GET parts 0 case)
    list(GET parts 1 name)
    add_test(NAME scene.${name}
      COMMAND ${KOLSKY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/results_folder_test.py ${case} $<TARGET_FILE:kolsky>
              ${CMAKE_CURRENT_SOURCE_DIR}/kill_dem_lattice.prm ${CMAKE_CURRENT_SOURCE_DIR}/analyze_shpb_synthetic.prm
              ${CMAKE_CURRENT_BINARY_DIR}/${name})
    set_tests_properties(scene.${name} PROPERTIES TIMEOUT 300)
  endforeach()
endif()

# Every scene gives the same bits on any thread count: a fracturing SHPB run
# (shpb_splitting cut to its first 60 us in the disc, some 500 broken bonds)
# and the bars alone, sparse and matrix-free, on 1 and on 2 threads.
if(shpb IN_LIST KOLSKY_SCENES)
  add_test(NAME scene.shpb_same_bits_on_1_and_2_threads
    COMMAND ${KOLSKY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/thread_count_test.py $<TARGET_FILE:kolsky>
            ${CMAKE_CURRENT_SOURCE_DIR}/shpb_splitting.prm ${CMAKE_CURRENT_BINARY_DIR}/threads_shpb
            "Integration/Specimen time=60e-6")
  set_tests_properties(scene.shpb_same_bits_on_1_and_2_threads PROPERTIES TIMEOUT 300)
endif()
if(bar_wave IN_LIST KOLSKY_SCENES)
  add_test(NAME scene.bar_wave_same_bits_on_1_and_2_threads
    COMMAND ${KOLSKY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/thread_count_test.py $<TARGET_FILE:kolsky>
            ${CMAKE_CURRENT_SOURCE_DIR}/bar_wave_axisymmetric.prm ${CMAKE_CURRENT_BINARY_DIR}/threads_bar_wave
            "Bar/Stiffness operator=sparse matrix")
  add_test(NAME scene.bar_wave_matrix_free_same_bits_on_1_and_2_threads
    COMMAND ${KOLSKY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/thread_count_test.py $<TARGET_FILE:kolsky>
            ${CMAKE_CURRENT_SOURCE_DIR}/bar_wave_axisymmetric.prm ${CMAKE_CURRENT_BINARY_DIR}/threads_bar_wave_mf
            "Bar/Stiffness operator=matrix-free")
  set_tests_properties(scene.bar_wave_same_bits_on_1_and_2_threads
    scene.bar_wave_matrix_free_same_bits_on_1_and_2_threads PROPERTIES TIMEOUT 120)
endif()

# The wave-fidelity study in its quick form (examples/wave-fidelity): the
# orders, wave speeds and bounds its README states (wave_fidelity_test.py).
if(bar_wave IN_LIST KOLSKY_SCENES AND TARGET kolsky_dem)
  add_test(NAME example.wave_fidelity_quick
    COMMAND ${KOLSKY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/wave_fidelity_test.py $<TARGET_FILE:kolsky>
            ${CMAKE_SOURCE_DIR}/examples/wave-fidelity/run.py ${CMAKE_CURRENT_BINARY_DIR}/wave_fidelity)
  set_tests_properties(example.wave_fidelity_quick PROPERTIES TIMEOUT 300)
endif()

# A restart continues the same run: the time step in use and the scene's own
# measurements come from the checkpoint; a checkpoint that does not belong to
# the run, or is damaged, is refused (also by --validate). The tension
# lattice checkpoints at 50 and 100 us and breaks just after 100 us.
if(dem_lattice IN_LIST KOLSKY_SCENES)
  set(_restart_prm ${CMAKE_CURRENT_SOURCE_DIR}/dem_lattice_tension.prm)
  set(_restart_test ${KOLSKY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/restart_test.py $<TARGET_FILE:kolsky> ${_restart_prm})
  set(_checkpoints "DEM output/Checkpoint interval=5e-5")
  add_test(NAME scene.restart_with_automatic_step_continues_the_same_run
    COMMAND ${_restart_test} ${CMAKE_CURRENT_BINARY_DIR}/restart_automatic same-run "DEM output/Restart from" ${_checkpoints})
  add_test(NAME scene.restart_with_fixed_step_keeps_the_scene_measurements
    COMMAND ${_restart_test} ${CMAKE_CURRENT_BINARY_DIR}/restart_fixed same-run "DEM output/Restart from" ${_checkpoints}
            "Integration/Time step=1.2e-8" "DEM output/Sample interval=1e-6")
  add_test(NAME scene.restart_refuses_a_checkpoint_of_another_lattice
    COMMAND ${_restart_test} ${CMAKE_CURRENT_BINARY_DIR}/restart_other_lattice other-lattice "DEM output/Restart from" ${_checkpoints})
  add_test(NAME scene.restart_refuses_a_corrupted_checkpoint
    COMMAND ${_restart_test} ${CMAKE_CURRENT_BINARY_DIR}/restart_corrupted corrupted "DEM output/Restart from" ${_checkpoints})
  add_test(NAME scene.validate_refuses_a_bad_checkpoint
    COMMAND ${_restart_test} ${CMAKE_CURRENT_BINARY_DIR}/restart_validate validate "DEM output/Restart from" ${_checkpoints})
  set_tests_properties(scene.restart_with_automatic_step_continues_the_same_run
    scene.restart_with_fixed_step_keeps_the_scene_measurements scene.restart_refuses_a_checkpoint_of_another_lattice
    scene.restart_refuses_a_corrupted_checkpoint scene.validate_refuses_a_bad_checkpoint PROPERTIES TIMEOUT 120)
endif()

# The platen scenes continue a run the same way (the disc fails at 280 us
# with platens at 0.2 m/s; the checkpoint at 150 us comes before its peak).
if(brazilian IN_LIST KOLSKY_SCENES)
  add_test(NAME scene.brazilian_restart_continues_the_same_run
    COMMAND ${KOLSKY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/restart_test.py $<TARGET_FILE:kolsky>
            ${CMAKE_CURRENT_SOURCE_DIR}/brazilian_static.prm ${CMAKE_CURRENT_BINARY_DIR}/restart_brazilian same-run
            "Checkpoints/Restart from" "Platens/Velocity=0.2" "Checkpoints/Interval=1.5e-4")
  add_test(NAME scene.brazilian_restart_refuses_a_corrupted_checkpoint
    COMMAND ${KOLSKY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/restart_test.py $<TARGET_FILE:kolsky>
            ${CMAKE_CURRENT_SOURCE_DIR}/brazilian_static.prm ${CMAKE_CURRENT_BINARY_DIR}/restart_brazilian_corrupted
            corrupted "Checkpoints/Restart from" "Platens/Velocity=0.2" "Checkpoints/Interval=1.5e-4")
  set_tests_properties(scene.brazilian_restart_continues_the_same_run
    scene.brazilian_restart_refuses_a_corrupted_checkpoint PROPERTIES TIMEOUT 300)
endif()
if(uniaxial_compression IN_LIST KOLSKY_SCENES)
  add_test(NAME scene.uniaxial_compression_restart_continues_the_same_run
    COMMAND ${KOLSKY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/restart_test.py $<TARGET_FILE:kolsky>
            ${CMAKE_CURRENT_SOURCE_DIR}/uniaxial_compression.prm ${CMAKE_CURRENT_BINARY_DIR}/restart_uniaxial same-run
            "Checkpoints/Restart from" "Platens/Velocity=0.2" "Checkpoints/Interval=1e-4")
  set_tests_properties(scene.uniaxial_compression_restart_continues_the_same_run PROPERTIES TIMEOUT 300)
endif()

# The shpb scene continues a run the same way, the bars and their coupling
# with it: the flattened elastic disc between fem1d bars (the front reaches
# it at 193 us, the coupled phase ends at 253 us) checkpoints at 220 us in
# the coupled phase (at 180 us, before the disc wakes at 183 us, and at
# 300 us, with the faces released, too); between particle bars (front at
# 217 us, coupled until 277 us) at 240 us. A checkpoint of a run with another
# pulse, or a damaged one, is refused, by --validate too.
if(shpb IN_LIST KOLSKY_SCENES)
  set(_shpb_restart ${KOLSKY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/restart_test.py $<TARGET_FILE:kolsky>)
  set(_shpb_fe ${CMAKE_CURRENT_SOURCE_DIR}/shpb_flattened.prm)
  set(_shpb_fe_sets "Integration/Specimen time=60e-6" "Checkpoints/Interval=2.2e-4" "Threads=1")
  add_test(NAME scene.shpb_restart_continues_the_same_run
    COMMAND ${_shpb_restart} ${_shpb_fe} ${CMAKE_CURRENT_BINARY_DIR}/restart_shpb same-run
            "Checkpoints/Restart from" ${_shpb_fe_sets})
  # fem2d strips: their faces are flexible walls whose nodal state the checkpoint holds
  add_test(NAME scene.shpb_fem2d_restart_continues_the_same_run
    COMMAND ${_shpb_restart} ${_shpb_fe} ${CMAKE_CURRENT_BINARY_DIR}/restart_shpb_fem2d same-run
            "Checkpoints/Restart from" ${_shpb_fe_sets} "Incident bar/Model=fem2d" "Transmitted bar/Model=fem2d")
  add_test(NAME scene.shpb_restart_in_the_last_phase_continues_the_same_run
    COMMAND ${_shpb_restart} ${_shpb_fe} ${CMAKE_CURRENT_BINARY_DIR}/restart_shpb_last_phase same-run
            "Checkpoints/Restart from" "Integration/Specimen time=60e-6" "Checkpoints/Interval=3e-4" "Threads=1")
  add_test(NAME scene.shpb_restart_before_the_disc_wakes_continues_the_same_run
    COMMAND ${_shpb_restart} ${_shpb_fe} ${CMAKE_CURRENT_BINARY_DIR}/restart_shpb_bars_alone same-run
            "Checkpoints/Restart from" "Integration/Specimen time=60e-6" "Checkpoints/Interval=1.8e-4" "Threads=1")
  add_test(NAME scene.shpb_validate_refuses_a_bad_checkpoint
    COMMAND ${_shpb_restart} ${_shpb_fe} ${CMAKE_CURRENT_BINARY_DIR}/restart_shpb_validate validate
            "Checkpoints/Restart from" ${_shpb_fe_sets})
  add_test(NAME scene.shpb_particle_bars_restart_continues_the_same_run
    COMMAND ${_shpb_restart} ${CMAKE_CURRENT_SOURCE_DIR}/shpb_particle_bars.prm
            ${CMAKE_CURRENT_BINARY_DIR}/restart_shpb_particle_bars same-run "Checkpoints/Restart from"
            "Integration/Specimen time=60e-6" "Checkpoints/Interval=2.4e-4" "Threads=1")
  add_test(NAME scene.shpb_restart_refuses_a_checkpoint_of_another_run
    COMMAND ${_shpb_restart} ${_shpb_fe} ${CMAKE_CURRENT_BINARY_DIR}/restart_shpb_other "other:Pulse/Amplitude=30e6"
            "Checkpoints/Restart from" ${_shpb_fe_sets})
  add_test(NAME scene.shpb_restart_refuses_a_corrupted_checkpoint
    COMMAND ${_shpb_restart} ${_shpb_fe} ${CMAKE_CURRENT_BINARY_DIR}/restart_shpb_corrupted corrupted
            "Checkpoints/Restart from" ${_shpb_fe_sets})
  set_tests_properties(scene.shpb_restart_continues_the_same_run scene.shpb_fem2d_restart_continues_the_same_run
    scene.shpb_restart_in_the_last_phase_continues_the_same_run scene.shpb_particle_bars_restart_continues_the_same_run
    scene.shpb_restart_before_the_disc_wakes_continues_the_same_run scene.shpb_validate_refuses_a_bad_checkpoint
    scene.shpb_restart_refuses_a_checkpoint_of_another_run scene.shpb_restart_refuses_a_corrupted_checkpoint
    PROPERTIES TIMEOUT 400)
endif()

# kolsky sweep: its table against direct runs, killed and stopped sweeps
# resumed, two MPI ranks, a failed case, bad sweep input.
if(bar_wave IN_LIST KOLSKY_SCENES)
  find_program(KOLSKY_MPIEXEC NAMES mpiexec mpirun)
  if(NOT KOLSKY_MPIEXEC)
    set(KOLSKY_MPIEXEC "")
  endif()
  add_test(NAME scene.sweep_resumes_and_spreads_over_ranks
    COMMAND ${KOLSKY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/sweep_test.py $<TARGET_FILE:kolsky>
            ${CMAKE_CURRENT_SOURCE_DIR}/sweep_bar.prm ${CMAKE_CURRENT_BINARY_DIR}/sweep "${KOLSKY_MPIEXEC}")
  set_tests_properties(scene.sweep_resumes_and_spreads_over_ranks PROPERTIES TIMEOUT 600)
  if(TARGET kolsky_analysis)
    add_test(NAME scene.sweep_rate_fits_follow_the_table
      COMMAND ${KOLSKY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/sweep_rate_fits_test.py $<TARGET_FILE:kolsky>
              ${CMAKE_CURRENT_SOURCE_DIR}/sweep_bar.prm ${CMAKE_CURRENT_BINARY_DIR}/sweep_rate_fits)
    set_tests_properties(scene.sweep_rate_fits_follow_the_table PROPERTIES TIMEOUT 300)
  endif()
endif()

# Field snapshots: each index lists exactly the files its run wrote, the FE
# bar's stress in a snapshot is d'Alembert's, a run without the request
# writes none, the DEM fields agree with the crack log, and a killed shpb run
# leaves a valid index that its restart completes (snapshot_test.py).
foreach(case_scene_prm IN ITEMS bar-wave:bar_wave:bar_wave_fem1d none:bar_wave:bar_wave_fem1d
                                dem-lattice:dem_lattice:dem_lattice_tension brazilian:brazilian:brazilian_static
                                particle-bars:shpb:shpb_particle_bars_in_contact shpb-killed:shpb:shpb_flattened)
  string(REPLACE ":" ";" parts ${case_scene_prm})
  list(GET parts 0 case)
  list(GET parts 1 scene)
  list(GET parts 2 prm)
  if(scene IN_LIST KOLSKY_SCENES)
    add_test(NAME scene.snapshots_${case}
      COMMAND ${KOLSKY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/snapshot_test.py $<TARGET_FILE:kolsky> ${case}
              ${CMAKE_CURRENT_SOURCE_DIR}/${prm}.prm ${CMAKE_CURRENT_BINARY_DIR}/snapshots_${case})
    set_tests_properties(scene.snapshots_${case} PROPERTIES TIMEOUT 300)
  endif()
endforeach()
# kolsky calibrate: targets measured by hand at known scales of a small disc
# and a small block, reached from scale 1 and the scales recovered; the
# calibrated files reproduce the runs; resumed; bad calibration files.
if(brazilian IN_LIST KOLSKY_SCENES AND uniaxial_compression IN_LIST KOLSKY_SCENES)
  add_test(NAME scene.calibrate_recovers_known_scales
    COMMAND ${KOLSKY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/calibrate_test.py $<TARGET_FILE:kolsky>
            ${CMAKE_CURRENT_SOURCE_DIR}/brazilian_static.prm ${CMAKE_CURRENT_SOURCE_DIR}/uniaxial_compression.prm
            ${CMAKE_CURRENT_BINARY_DIR}/calibrate)
  set_tests_properties(scene.calibrate_recovers_known_scales PROPERTIES TIMEOUT 1500)
endif()

# The stability guards (escape, the stable step computed again) stop a run
# built to trigger each with exit 3, one line, a flushed run.h5 and the
# summary's reason; a run at Time step = 0 follows the stable step down; the
# shipped lattice, disc and block files run without a guard firing.
if(dem_lattice IN_LIST KOLSKY_SCENES AND brazilian IN_LIST KOLSKY_SCENES AND uniaxial_compression IN_LIST KOLSKY_SCENES
   AND shpb IN_LIST KOLSKY_SCENES)
  add_test(NAME scene.guards
    COMMAND ${KOLSKY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/guards_test.py $<TARGET_FILE:kolsky> ${CMAKE_SOURCE_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/guards)
  set_tests_properties(scene.guards PROPERTIES TIMEOUT 300)
endif()
