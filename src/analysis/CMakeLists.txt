kolsky_add_module(NAME analysis
  SOURCES three_wave.cc three_wave_io.cc equilibrium.cc fits.cc rate_study.cc failure_stages.cc fragments.cc particle_damage.cc crack_pattern.cc disc_elasticity.cc specimen_gauges.cc calibration.cc lab_record.cc
  DEPENDS kolsky_core Eigen3::Eigen)
