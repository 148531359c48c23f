# PERI-SHPB: a LAMMPS plugin package for peridynamic simulation of SHPB tests.
# Configure through tools/setup.sh (make run / make test), or by hand:
#   cmake -S . -B build -DLAMMPS_SOURCE_DIR=/path/to/lammps/src -DLAMMPS_BUILD_DIR=/path/to/build
cmake_minimum_required(VERSION 3.16)
project(peri_shpb VERSION 0.1 LANGUAGES CXX)

if(CMAKE_SOURCE_DIR STREQUAL CMAKE_BINARY_DIR)
  message(FATAL_ERROR "Build out of source: cmake -S . -B build")
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

set(LAMMPS_SOURCE_DIR "" CACHE PATH "LAMMPS src/ directory (headers) the plugin is built against")
set(LAMMPS_BUILD_DIR "" CACHE PATH "LAMMPS build directory holding the lmp executable (for tests)")
if(NOT EXISTS "${LAMMPS_SOURCE_DIR}/lammps.h")
  message(FATAL_ERROR "LAMMPS_SOURCE_DIR must point to LAMMPS's src/ directory (lammps.h not found "
    "in '${LAMMPS_SOURCE_DIR}'); tools/setup.sh fetches and builds LAMMPS if you have none")
endif()

find_package(MPI REQUIRED COMPONENTS CXX)

# The bond loop is written for the vector units of the machine that builds it (AVX-512,
# AVX2 or plain C++, see src/PERI-SHPB/peri_simd.h): by default the plugin is compiled for
# that machine's instruction set. PERI_SHPB_NATIVE=OFF builds for generic x86-64 (or the
# compiler's default target), which runs anywhere and is 5-7x slower in the bond loop.
option(PERI_SHPB_NATIVE "compile for the instruction set of the building machine (-march=native)" ON)
if(PERI_SHPB_NATIVE)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag("-march=native" PERI_SHPB_HAVE_MARCH_NATIVE)
  if(PERI_SHPB_HAVE_MARCH_NATIVE)
    set(PERI_SHPB_ARCH_FLAGS -march=native)
  else()
    message(WARNING "PERI_SHPB_NATIVE: the compiler does not take -march=native; portable build")
  endif()
endif()
# -ffp-contract=off: scalar code is not fused into FMAs behind its back, so that reference
# lengths and stretches round as in LAMMPS's own PERI package (built without contraction),
# whatever the target; the vectorised bond loop asks for its FMAs explicitly
set(PERI_SHPB_OPT_FLAGS -O3 ${PERI_SHPB_ARCH_FLAGS} -ffp-contract=off)
message(STATUS "PERI-SHPB compile flags: ${PERI_SHPB_OPT_FLAGS}")

# pure numerical kernels: no LAMMPS dependency, unit-tested on their own
find_path(FFTW3_INCLUDE_DIR fftw3.h)
find_library(FFTW3_LIBRARY NAMES fftw3)
if(NOT FFTW3_INCLUDE_DIR OR NOT FFTW3_LIBRARY)
  message(FATAL_ERROR "FFTW3 not found (Debian: libfftw3-dev); the bar dispersion needs it")
endif()
add_library(peri_shpb_kernels STATIC
  src/PERI-SHPB/peri_pmb_kernels.cpp
  src/PERI-SHPB/peri_material.cpp
  src/PERI-SHPB/peri_gc_law.cpp
  src/PERI-SHPB/peri_gc_law_constant.cpp
  src/PERI-SHPB/peri_gc_law_linear.cpp
  src/PERI-SHPB/peri_gc_law_power.cpp
  src/PERI-SHPB/peri_quadrature.cpp
  src/PERI-SHPB/peri_quadrature_rule.cpp
  src/PERI-SHPB/peri_quadrature_none.cpp
  src/PERI-SHPB/peri_quadrature_lammps.cpp
  src/PERI-SHPB/peri_quadrature_gauss.cpp
  src/PERI-SHPB/peri_quadrature_reference.cpp
  src/PERI-SHPB/peri_bond_table.cpp
  src/PERI-SHPB/peri_restart_record.cpp
  src/PERI-SHPB/shpb_pulse.cpp
  src/PERI-SHPB/shpb_bar_solver.cpp
  src/PERI-SHPB/shpb_bar_properties.cpp
  src/PERI-SHPB/shpb_dispersion.cpp
  src/PERI-SHPB/peri_fragments.cpp
  src/PERI-SHPB/shpb_contact_law.cpp
  src/PERI-SHPB/shpb_contact_penalty.cpp
  src/PERI-SHPB/shpb_contact_foundation.cpp
  src/PERI-SHPB/shpb_contact_hertz.cpp
  src/PERI-SHPB/shpb_contact_hertz_interface.cpp
  src/PERI-SHPB/shpb_specimen_surface.cpp)
target_include_directories(peri_shpb_kernels PUBLIC src/PERI-SHPB ${FFTW3_INCLUDE_DIR})
target_link_libraries(peri_shpb_kernels PUBLIC ${FFTW3_LIBRARY})
# the kernels and everything that includes the bond loop's header get the same target
target_compile_options(peri_shpb_kernels PUBLIC ${PERI_SHPB_OPT_FLAGS})

# the plugin: thin LAMMPS styles on top of the kernels
add_library(perishpbplugin MODULE
  src/PERI-SHPB/peri_shpb_plugin.cpp
  src/PERI-SHPB/pair_peri_pmb_rate.cpp
  src/PERI-SHPB/pair_peri_pmb_rate_compat.cpp
  src/PERI-SHPB/peri_rate_source.cpp
  src/PERI-SHPB/peri_rate_constant.cpp
  src/PERI-SHPB/peri_rate_variable.cpp
  src/PERI-SHPB/peri_rate_local.cpp
  src/PERI-SHPB/fix_peri_dg.cpp
  src/PERI-SHPB/peri_correction.cpp
  src/PERI-SHPB/peri_correction_energy.cpp
  src/PERI-SHPB/peri_correction_isotropic.cpp
  src/PERI-SHPB/fix_shpb_bar.cpp
  src/PERI-SHPB/compute_shpb_gauge.cpp
  src/PERI-SHPB/compute_peri_fragments.cpp
  src/PERI-SHPB/fix_peri_neigh_dg.cpp)
# PERI/: fix_peri_neigh.h, the base of fix PERI_NEIGH/DG (LAMMPS's compute damage/atom)
target_include_directories(perishpbplugin PRIVATE ${LAMMPS_SOURCE_DIR} ${LAMMPS_SOURCE_DIR}/PERI
  src/PERI-SHPB)
target_compile_definitions(perishpbplugin PRIVATE LAMMPS_SMALLBIG)
target_link_libraries(perishpbplugin PRIVATE peri_shpb_kernels MPI::MPI_CXX)
set_target_properties(perishpbplugin PROPERTIES PREFIX "" SUFFIX ".so"
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/plugins LINK_FLAGS "-rdynamic")
target_compile_options(perishpbplugin PRIVATE -Wall -Wextra -Wno-unused-parameter)

# the bond loop alone, against a plain scalar loop (doc/performance.rst)
add_executable(bench_bond_kernel bench/bench_bond_kernel.cpp)
target_link_libraries(bench_bond_kernel PRIVATE peri_shpb_kernels)

# where bin/lmp finds LAMMPS and the plugin
file(WRITE ${CMAKE_BINARY_DIR}/lammps.env
  "LMP_EXE=${LAMMPS_BUILD_DIR}/lmp\nPLUGIN_DIR=${CMAKE_BINARY_DIR}/plugins\n")

enable_testing()
add_subdirectory(tests)
