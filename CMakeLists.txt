cmake_minimum_required(VERSION 3.21)
project(meltable VERSION 0.1.0 LANGUAGES C CXX)

# meltable: Meltable-DEM (Gan, Rognon & Einav 2012) compiled into LIGGGHTS 3.8.0.
# Builds one MPI executable, lmp_meltable = stock LIGGGHTS + the package's styles.
# See docs/building.md.

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# LIGGGHTS's own makefiles use -O2; keep the same so stock timings compare.
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG" CACHE STRING "" FORCE)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS ON)

option(MELTABLE_USE_CCACHE "Compile through ccache when it is installed" ON)
if(MELTABLE_USE_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  find_program(CCACHE_PROGRAM ccache)
  if(CCACHE_PROGRAM)
    set(CMAKE_C_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
    set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
    message(STATUS "meltable: compiling through ${CCACHE_PROGRAM}")
  endif()
endif()
option(MELTABLE_BUILD_TESTS "Build the unit tests and register the deck tests with ctest" ON)

# The instruction set: every source (stock LIGGGHTS, the package, the unit
# tests) compiled for the build machine's processor by default.  Always
# (whatever the instruction set, where the compiler takes it)
# -ffp-contract=off: no a*b+c becomes a fused multiply-add, so the results
# do not depend on MELTABLE_ARCH, bit for bit (bench/bit_identity.py;
# docs/building.md, docs/performance.md "The build machine's instruction
# set").  MELTABLE_ARCH empty: the compiler's default; any other value goes
# to -march= (x86-64-v3, znver3, ...: for a cluster whose compute nodes
# differ from the machine that builds).
set(MELTABLE_ARCH "native" CACHE STRING
    "-march= of every source (native: the build machine's processor; empty: the compiler's default)")
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag("-ffp-contract=off" MELTABLE_FP_CONTRACT_OFF_ACCEPTED)
if(MELTABLE_FP_CONTRACT_OFF_ACCEPTED)
  add_compile_options(-ffp-contract=off)
endif()
# what the build took, for the version string of the executable's banner
# (cmake/LiggghtsStage.cmake): the -march value, or "generic"
set(MELTABLE_ARCH_BUILT "generic")
if(NOT MELTABLE_ARCH STREQUAL "")
  string(MAKE_C_IDENTIFIER "${MELTABLE_ARCH}" _meltable_arch_id)
  check_cxx_compiler_flag("-march=${MELTABLE_ARCH}" MELTABLE_ARCH_ACCEPTED_${_meltable_arch_id})
  if(MELTABLE_ARCH_ACCEPTED_${_meltable_arch_id})
    add_compile_options("-march=${MELTABLE_ARCH}")
    set(MELTABLE_ARCH_BUILT "-march=${MELTABLE_ARCH}")
    message(STATUS "meltable: compiling for -march=${MELTABLE_ARCH}")
  elseif(MELTABLE_ARCH STREQUAL "native")
    message(STATUS "meltable: the compiler does not take -march=native; its default instruction set")
  else()
    message(FATAL_ERROR "meltable: MELTABLE_ARCH '${MELTABLE_ARCH}': the compiler does not take "
            "-march=${MELTABLE_ARCH} (allowed: native, a processor name the compiler knows, or empty for "
            "its default)")
  endif()
endif()

find_package(MPI COMPONENTS CXX)
if(NOT MPI_CXX_FOUND)
  message(FATAL_ERROR
    "meltable: no MPI C++ compiler/library was found; LIGGGHTS needs MPI.\n"
    "Fix: install Open MPI (Debian: apt-get install libopenmpi-dev openmpi-bin, "
    "or run scripts/setup.sh), or point MPI_CXX_COMPILER at your mpicxx.")
endif()

set(MELTABLE_PACKAGE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/src_meltable")
include(cmake/LiggghtsSource.cmake)
include(cmake/LiggghtsStage.cmake)

# The package's sources.  Reconfigure when files are added or removed.
file(GLOB MELTABLE_SOURCES CONFIGURE_DEPENDS "${MELTABLE_PACKAGE_DIR}/*.cpp")
file(GLOB MELTABLE_HEADERS CONFIGURE_DEPENDS "${MELTABLE_PACKAGE_DIR}/*.h")
# The style headers depend on which package headers register styles.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${MELTABLE_HEADERS})

# Stock LIGGGHTS: compiled once into an object library, warnings silenced
# (they are upstream's, not ours).
add_library(liggghts_stock OBJECT ${LIGGGHTS_STAGE_SOURCES})
target_include_directories(liggghts_stock PUBLIC "${LIGGGHTS_STAGE_DIR}" "${MELTABLE_PACKAGE_DIR}")
target_link_libraries(liggghts_stock PUBLIC MPI::MPI_CXX)
target_compile_options(liggghts_stock PRIVATE -w)

add_executable(lmp_meltable $<TARGET_OBJECTS:liggghts_stock> ${MELTABLE_SOURCES})
target_include_directories(lmp_meltable PRIVATE "${LIGGGHTS_STAGE_DIR}" "${MELTABLE_PACKAGE_DIR}")
target_link_libraries(lmp_meltable PRIVATE MPI::MPI_CXX)
target_compile_options(lmp_meltable PRIVATE -Wall -Wno-unused-parameter)
# The package's own sources at -O3 (stock LIGGGHTS stays at its -O2): the
# contact loop gains complete unrolling of its 3-vector loops and loop
# unswitching (docs/performance.md, "Compiler flags").  No fast-math: the
# IEEE operations and their order are the source's, so results are bit for
# bit those of -O2 (bench/bit_identity.py).  -fno-math-errno: the math
# functions need not set errno (nothing here reads it), so a square root is
# the bare IEEE instruction without a test and a call for negative
# arguments; the results are the same.
set(MELTABLE_PACKAGE_OPT_FLAGS "-O3 -fno-math-errno" CACHE STRING
    "Optimisation flags of the package's sources in Release builds (stock LIGGGHTS: -O2)")
separate_arguments(_meltable_opt_flags UNIX_COMMAND "${MELTABLE_PACKAGE_OPT_FLAGS}")
target_compile_options(lmp_meltable PRIVATE "$<$<CONFIG:Release>:${_meltable_opt_flags}>")
install(TARGETS lmp_meltable RUNTIME DESTINATION bin)

if(MELTABLE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
