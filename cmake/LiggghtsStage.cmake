# Stage a buildable copy of LIGGGHTS 3.8.0 src/ in the build tree:
#   1. write the files the package's anchored fixes change (cmake/liggghts-fixes.cmake),
#   2. copy the other pristine sources (minus files a non-VTK build cannot compile),
#   3. generate the style_*.h registration headers over the stock headers plus
#      the package's own headers in src_meltable/.
# Every file is written only when its content changes, so a reconfigure with no
# change recompiles nothing.
#
# Inputs:  LIGGGHTS_PRISTINE_SRC, MELTABLE_PACKAGE_DIR
# Results: LIGGGHTS_STAGE_DIR, LIGGGHTS_STAGE_SOURCES

set(LIGGGHTS_STAGE_DIR "${CMAKE_BINARY_DIR}/liggghts-src")
file(MAKE_DIRECTORY "${LIGGGHTS_STAGE_DIR}")

# dump_mesh_vtk includes VTK headers unconditionally: leave it out without VTK.
set(_excluded dump_mesh_vtk.h dump_mesh_vtk.cpp)

function(meltable_write_if_different path content)
  if(EXISTS "${path}")
    file(READ "${path}" _old)
    if(_old STREQUAL content)
      return()
    endif()
  endif()
  file(WRITE "${path}" "${content}")
endfunction()

# --- 1. patch ----------------------------------------------------------------
# meltable_fix(<file> <name> <anchor> <replacement>): replace the one occurrence
# of <anchor> in the staged (pristine) copy of <file>; stop loudly if it is not
# found exactly once.
function(meltable_fix file name anchor replacement)
  set(_src "${LIGGGHTS_PRISTINE_SRC}/${file}")
  file(READ "${_src}" _text)
  string(FIND "${_text}" "${anchor}" _pos)
  if(_pos EQUAL -1)
    message(FATAL_ERROR
      "meltable: fix '${name}' cannot find its anchor text in ${_src}:\n${anchor}\n"
      "This LIGGGHTS tree differs from 3.8.0; check cmake/liggghts-fixes.cmake against it.")
  endif()
  string(REPLACE "${anchor}" "@@MELTABLE_ANCHOR@@" _probe "${_text}")
  string(REGEX MATCHALL "@@MELTABLE_ANCHOR@@" _hits "${_probe}")
  list(LENGTH _hits _n)
  if(NOT _n EQUAL 1)
    message(FATAL_ERROR "meltable: fix '${name}': anchor occurs ${_n} times in ${_src}, expected once.")
  endif()
  string(REPLACE "${anchor}" "${replacement}" _text "${_text}")
  meltable_write_if_different("${LIGGGHTS_STAGE_DIR}/${file}" "${_text}")
  set_property(GLOBAL APPEND PROPERTY MELTABLE_PATCHED_FILES "${file}")
  message(STATUS "meltable: applied fix '${name}' to ${file}")
endfunction()
include("${CMAKE_CURRENT_LIST_DIR}/liggghts-fixes.cmake")

# --- 2. copy the rest -------------------------------------------------------
file(GLOB _pristine RELATIVE "${LIGGGHTS_PRISTINE_SRC}"
     "${LIGGGHTS_PRISTINE_SRC}/*.cpp" "${LIGGGHTS_PRISTINE_SRC}/*.h")
list(REMOVE_ITEM _pristine ${_excluded})
list(SORT _pristine)
set(LIGGGHTS_STAGE_SOURCES "")
get_property(_patched GLOBAL PROPERTY MELTABLE_PATCHED_FILES)
foreach(f IN LISTS _pristine)
  if(NOT f IN_LIST _patched)
    file(COPY_FILE "${LIGGGHTS_PRISTINE_SRC}/${f}" "${LIGGGHTS_STAGE_DIR}/${f}" ONLY_IF_DIFFERENT)
  endif()
  if(f MATCHES "\\.cpp$")
    list(APPEND LIGGGHTS_STAGE_SOURCES "${LIGGGHTS_STAGE_DIR}/${f}")
  endif()
endforeach()
# Stale files from an earlier configure (e.g. after a source-tree change) go.
file(GLOB _staged RELATIVE "${LIGGGHTS_STAGE_DIR}" "${LIGGGHTS_STAGE_DIR}/*.cpp" "${LIGGGHTS_STAGE_DIR}/*.h")
foreach(f IN LISTS _staged)
  if(NOT f IN_LIST _pristine AND NOT f MATCHES "^(style_.*|version_liggghts)\\.h$")
    file(REMOVE "${LIGGGHTS_STAGE_DIR}/${f}")
  endif()
endforeach()

# A version header without a build date (Make.sh stamps the date, which would
# force a rebuild of every file that includes it on each reconfigure), naming
# the instruction set the build compiled for (MELTABLE_ARCH_BUILT, CMakeLists),
# so that a log's banner says which build ran.
file(READ "${LIGGGHTS_PRISTINE_SRC}/version_liggghts.txt" _ver)
file(READ "${LIGGGHTS_PRISTINE_SRC}/version_liggghts_branch.txt" _branch)
string(STRIP "${_ver}" _ver)
string(STRIP "${_branch}" _branch)
meltable_write_if_different("${LIGGGHTS_STAGE_DIR}/version_liggghts.h"
  "#define LIGGGHTS_VERSION \"${_branch} ${_ver} + meltable ${PROJECT_VERSION}, ${MELTABLE_ARCH_BUILT}\"\n")

# --- 3. style headers ----------------------------------------------------------
# Run LIGGGHTS's own Make.sh (style and models) in a scratch folder holding
# every header that may register a style, then copy its outputs if changed.
set(_scratch "${CMAKE_BINARY_DIR}/_deps/style-scratch")
file(REMOVE_RECURSE "${_scratch}")
file(MAKE_DIRECTORY "${_scratch}")
file(GLOB _stock_headers "${LIGGGHTS_STAGE_DIR}/*.h")
list(FILTER _stock_headers EXCLUDE REGEX "/(style_[^/]*|version_liggghts)\\.h$")
file(GLOB _package_headers "${MELTABLE_PACKAGE_DIR}/*.h")
file(COPY ${_stock_headers} ${_package_headers}
          "${LIGGGHTS_PRISTINE_SRC}/Make.sh"
          "${LIGGGHTS_PRISTINE_SRC}/version_liggghts.txt"
          "${LIGGGHTS_PRISTINE_SRC}/version_liggghts_branch.txt"
     DESTINATION "${_scratch}")
foreach(_what style models)
  execute_process(COMMAND sh Make.sh ${_what} WORKING_DIRECTORY "${_scratch}"
                  RESULT_VARIABLE _rc OUTPUT_VARIABLE _out ERROR_VARIABLE _err)
  if(NOT _rc EQUAL 0)
    message(FATAL_ERROR "meltable: 'sh Make.sh ${_what}' failed (${_rc}):\n${_out}\n${_err}")
  endif()
endforeach()
file(GLOB _styles RELATIVE "${_scratch}" "${_scratch}/style_*.h")
foreach(f IN LISTS _styles)
  file(COPY_FILE "${_scratch}/${f}" "${LIGGGHTS_STAGE_DIR}/${f}" ONLY_IF_DIFFERENT)
endforeach()
file(REMOVE_RECURSE "${_scratch}")
