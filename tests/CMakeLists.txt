# ctest drives every test: C++ unit tests of the package's pure functions
# (GoogleTest) and deck tests that run lmp_meltable on 1 and 2 MPI ranks and
# check its output with pytest.

find_package(GTest)
if(NOT GTest_FOUND)
  message(FATAL_ERROR "meltable: GoogleTest not found.\n"
    "Fix: apt-get install libgtest-dev (or run scripts/setup.sh), or configure with -DMELTABLE_BUILD_TESTS=OFF.")
endif()
# scripts/setup.sh passes -DPython3_EXECUTABLE=<its virtual environment>/bin/python
find_package(Python3 COMPONENTS Interpreter REQUIRED)

file(GLOB _unit_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp")
add_executable(meltable_unit_tests ${_unit_sources})
target_include_directories(meltable_unit_tests PRIVATE "${MELTABLE_PACKAGE_DIR}")
target_link_libraries(meltable_unit_tests PRIVATE GTest::gtest GTest::gtest_main)
target_compile_options(meltable_unit_tests PRIVATE -Wall)
# the docs tables generated from the code are checked against docs/
target_compile_definitions(meltable_unit_tests PRIVATE MELTABLE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
include(GoogleTest)
gtest_discover_tests(meltable_unit_tests TEST_PREFIX "unit." PROPERTIES LABELS unit)

# Python tests: one ctest entry per pytest file.  decks/ run lmp_meltable
# under MPI (executable and launcher come through the environment); build/
# checks the configure's error messages.
set(MELTABLE_MPIEXEC "${MPIEXEC_EXECUTABLE}")
# ctest -j N (scripts/test.sh passes -j with the machine's core count) runs
# tests side by side.  A deck test that starts 2-rank runs asks for 2
# processors, so it runs alone on a 2-core machine; these deck tests run
# LIGGGHTS on one rank only and ask for one (the launcher does not bind ranks
# to cores, meltable_post.base.launch.mpi_env, so two of them get a core each).
set(MELTABLE_ONE_RANK_DECK_TESTS
    test_bad_input test_melt_layer_bad_input test_wall_bad_input test_errors_catalogue
    test_shear_cell_restart test_shear_cell_resume test_shear_cell_ledger test_soak_short
    test_dissipation_closure test_wall_contain test_heat_every test_bond_events_file test_close_pairs
    test_ledger_switch test_banner)
foreach(kind_dir deck:decks build:build post:post)
  string(REPLACE ":" ";" _kd "${kind_dir}")
  list(GET _kd 0 kind)
  list(GET _kd 1 dir)
  file(GLOB _py_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${dir}/test_*.py")
  foreach(t IN LISTS _py_tests)
    get_filename_component(_name "${t}" NAME_WE)
    add_test(NAME "${kind}.${_name}"
             COMMAND "${Python3_EXECUTABLE}" -m pytest -q -p no:cacheprovider "${t}"
             WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
    set_tests_properties("${kind}.${_name}" PROPERTIES LABELS ${kind} TIMEOUT 1800
      ENVIRONMENT "MELTABLE_LMP=$<TARGET_FILE:lmp_meltable>;MELTABLE_PYTHON=${Python3_EXECUTABLE};MELTABLE_MPIEXEC=${MELTABLE_MPIEXEC};MELTABLE_WORKDIR=${CMAKE_CURRENT_BINARY_DIR}/deck-runs;PYTHONPATH=${PROJECT_SOURCE_DIR}/post:${CMAKE_CURRENT_SOURCE_DIR}/decks")
    if(kind STREQUAL "deck" AND NOT _name IN_LIST MELTABLE_ONE_RANK_DECK_TESTS)
      set_tests_properties("${kind}.${_name}" PROPERTIES PROCESSORS 2)
    endif()
  endforeach()
endforeach()
