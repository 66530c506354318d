# Each scene: kolsky_scene(NAME <name> SOURCES <files> MODULES <modules it uses>)
kolsky_scene(NAME analyze_shpb SOURCES analyze_shpb.cc MODULES analysis)
# analyze_shpb corrects dispersion with fem's Pochhammer-Chree curve when fem is built.
if(analyze_shpb IN_LIST KOLSKY_SCENES AND TARGET kolsky_fem)
  list(APPEND scene_modules kolsky_fem)
  list(APPEND scene_definitions KOLSKY_HAVE_DISPERSION_CORRECTION=1)
endif()
kolsky_scene(NAME bar_wave SOURCES bar_wave.cc snapshots.cc bar_choice.cc time_loop.cc progress.cc parameter_blocks.cc MODULES fem)
# bar_wave offers the particle bar (Bar/Model = particles) when dem is built.
if(bar_wave IN_LIST KOLSKY_SCENES AND TARGET kolsky_dem)
  list(APPEND scene_modules kolsky_dem)
  list(APPEND scene_definitions KOLSKY_HAVE_PARTICLE_BARS=1)
endif()
kolsky_scene(NAME dem_lattice SOURCES dem_lattice.cc snapshots.cc particle_snapshots.cc dem_guards.cc restart.cc time_loop.cc progress.cc parameter_blocks.cc MODULES dem analysis)
kolsky_scene(NAME specimen SOURCES specimen.cc MODULES dem grains)
kolsky_scene(NAME shpb SOURCES shpb.cc shpb_bars.cc snapshots.cc particle_snapshots.cc bar_choice.cc disc_specimen.cc dem_guards.cc time_loop.cc progress.cc parameter_blocks.cc MODULES dem fem coupling grains analysis)
kolsky_scene(NAME brazilian SOURCES brazilian.cc snapshots.cc particle_snapshots.cc restart.cc disc_specimen.cc dem_guards.cc time_loop.cc progress.cc parameter_blocks.cc MODULES dem grains analysis)
# The block's uniaxial compression shares the Brazilian scene's platens.
kolsky_scene(NAME uniaxial_compression SOURCES brazilian.cc snapshots.cc particle_snapshots.cc restart.cc disc_specimen.cc dem_guards.cc time_loop.cc progress.cc parameter_blocks.cc MODULES dem grains analysis)
