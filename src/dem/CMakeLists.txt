kolsky_add_module(NAME dem
  SOURCES model.cc model_io.cc neighbour_list.cc contacts.cc walls.cc energy_account.cc crack_log.cc
          stable_step.cc integration.cc contact_class_input.cc lattice.cc benchmark.cc measurement.cc
          square_lattice.cc particle_bar.cc particle_bar_contact.cc
  DEPENDS kolsky_core kolsky_io Eigen3::Eigen)
# sqrt without the errno branch (the result bits are the same: IEEE sqrt is
# correctly rounded either way). -fno-trapping-math lets the contact kernel's
# selections be if-converted and vectorised (values are unchanged; only FP
# exception flags, which nothing reads, may be raised differently).
if(TARGET kolsky_dem)
  target_compile_options(kolsky_dem PRIVATE -fno-math-errno -fno-trapping-math)
endif()
