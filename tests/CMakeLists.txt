# ctest: GoogleTest unit tests of the pure kernels, and LAMMPS deck tests (pytest modules in
# tests/decks/, one ctest entry each), which compare against theory, against LAMMPS's own PERI
# package run in the same test, or against stored reference outputs with stated tolerances.
find_package(GTest REQUIRED)

add_executable(test_peri_pmb_kernels unit/test_peri_pmb_kernels.cpp)
target_link_libraries(test_peri_pmb_kernels PRIVATE peri_shpb_kernels GTest::gtest_main)
gtest_discover_tests(test_peri_pmb_kernels PROPERTIES LABELS unit)
foreach(t test_bar_solver test_dispersion test_bar_properties test_shpb_gauge_kernel
    test_peri_quadrature test_contact test_peri_bond_table test_peri_restart_record)
  add_executable(${t} unit/${t}.cpp)
  target_link_libraries(${t} PRIVATE peri_shpb_kernels GTest::gtest_main)
  gtest_discover_tests(${t} PROPERTIES LABELS unit TIMEOUT 60)
endforeach()
# prefixed so that `ctest -R fragment` runs these together with deck.test_fragments
add_executable(test_peri_fragments unit/test_peri_fragments.cpp)
target_link_libraries(test_peri_fragments PRIVATE peri_shpb_kernels GTest::gtest_main)
gtest_discover_tests(test_peri_fragments TEST_PREFIX "peri_fragments." PROPERTIES LABELS unit
  TIMEOUT 60)

set(PYTHON_EXE /usr/bin/python3)
file(GLOB DECK_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/decks/test_*.py)
# the blind diagnoses take minutes each: one ctest entry per case, so that they run in
# parallel and each has its own time limit; the cases are the null one and one per effect of
# the registry (python/peri_shpb/effects) and its two-effect BLIND_PAIRS, read from it, so a
# new effect gets its entry
execute_process(
  COMMAND ${PYTHON_EXE} -c "import sys; sys.path.insert(0, sys.argv[1]); from peri_shpb.effects import BLIND_PAIRS, EFFECTS; print(';'.join(['null', *EFFECTS, *BLIND_PAIRS]), end='')" ${PROJECT_SOURCE_DIR}/python
  OUTPUT_VARIABLE DIAGNOSE_BLIND_CASES RESULT_VARIABLE blind_rc ERROR_VARIABLE blind_err)
if(NOT blind_rc EQUAL 0)
  message(FATAL_ERROR "could not read the effect registry with ${PYTHON_EXE}: ${blind_err}")
endif()
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/python/peri_shpb/effects/__init__.py)
foreach(test_file ${DECK_TESTS})
  get_filename_component(test_name ${test_file} NAME_WE)
  if(test_name STREQUAL "test_diagnose_blind")
    foreach(case ${DIAGNOSE_BLIND_CASES})
      # -rP: a passing case prints its fits too, so that CI's log holds the blind figures
      add_test(NAME deck.${test_name}.${case}
        COMMAND ${PYTHON_EXE} -m pytest -q -rP -p no:cacheprovider ${test_file} -k "[${case}]"
        WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/decks)
      # the longest first (ctest runs by descending COST when it has no timings of its own,
      # as in a fresh clone), so that no long case starts last and runs alone: a pair took
      # 990-1510 s in CI, a single effect 370-560 s, the null case 300 s
      if(case MATCHES "\\+")
        set(cost 1500)
      elseif(case STREQUAL "null")
        set(cost 300)
      else()
        set(cost 550)
      endif()
      set_tests_properties(deck.${test_name}.${case} PROPERTIES LABELS deck TIMEOUT 3000
        COST ${cost}
        ENVIRONMENT "PERI_SHPB_BUILD=${CMAKE_BINARY_DIR};PERI_SHPB_ROOT=${PROJECT_SOURCE_DIR}")
    endforeach()
    continue()
  endif()
  # --durations: the log names the slowest tests of each module, where CI time can be cut
  add_test(NAME deck.${test_name}
    COMMAND ${PYTHON_EXE} -m pytest -q --durations=5 -p no:cacheprovider ${test_file}
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/decks)
  # the quick forms of the benchmarks: 899 s in CI on 2026-12-24, the longest entry after
  # the blind pairs
  if(test_name STREQUAL "test_perf_benches")
    set_tests_properties(deck.${test_name} PROPERTIES COST 900)
  endif()
  set_tests_properties(deck.${test_name} PROPERTIES LABELS deck TIMEOUT 1200
    ENVIRONMENT "PERI_SHPB_BUILD=${CMAKE_BINARY_DIR};PERI_SHPB_ROOT=${PROJECT_SOURCE_DIR}")
endforeach()
