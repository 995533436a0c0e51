# Locate a pristine LIGGGHTS-PUBLIC 3.8.0 source tree.
#
# Either the user gives -DLIGGGHTS_SOURCE_DIR=<tree> (used read-only, never
# modified), or the Debian source tarball is fetched once into a cache outside
# the build tree, verified by its SHA-256, and unpacked into the build tree.
#
# Result: LIGGGHTS_PRISTINE_SRC = <tree>/src

set(LIGGGHTS_TARBALL_NAME "liggghts_3.8.0+repack1.orig.tar.xz")
set(LIGGGHTS_TARBALL_SHA256
    "c18721d9a870c5170f03b91e4f1ffe13335c66ed1f0ff2c64ebd3be91c37867a")
set(LIGGGHTS_TARBALL_URLS
    "http://deb.debian.org/debian/pool/main/l/liggghts/liggghts_3.8.0%2brepack1.orig.tar.xz"
    "https://deb.debian.org/debian/pool/main/l/liggghts/liggghts_3.8.0%2brepack1.orig.tar.xz"
    "https://snapshot.debian.org/archive/debian/20250520T000000Z/pool/main/l/liggghts/liggghts_3.8.0%2brepack1.orig.tar.xz"
    CACHE STRING "Where the LIGGGHTS 3.8.0 source tarball is downloaded from, tried in order")

if(DEFINED ENV{XDG_CACHE_HOME} AND NOT "$ENV{XDG_CACHE_HOME}" STREQUAL "")
  set(_meltable_default_cache "$ENV{XDG_CACHE_HOME}/meltable")
else()
  set(_meltable_default_cache "$ENV{HOME}/.cache/meltable")
endif()
set(LIGGGHTS_CACHE_DIR "${_meltable_default_cache}" CACHE PATH
    "Folder (outside the build tree) that keeps the downloaded LIGGGHTS tarball")
set(LIGGGHTS_SOURCE_DIR "" CACHE PATH
    "Your own LIGGGHTS-PUBLIC 3.8.0 tree (read-only); empty = fetch Debian's source tarball")
set(LIGGGHTS_TARBALL "" CACHE FILEPATH
    "A local copy of ${LIGGGHTS_TARBALL_NAME} (verified by SHA-256); empty = use the cache / download")

function(_meltable_check_tree tree how)
  if(NOT IS_DIRECTORY "${tree}/src")
    message(FATAL_ERROR
      "meltable: ${how} '${tree}' has no src/ folder, so it is not a LIGGGHTS-PUBLIC tree.\n"
      "Fix: point LIGGGHTS_SOURCE_DIR at the top of a LIGGGHTS-PUBLIC 3.8.0 checkout "
      "(the folder holding src/ and examples/), or leave it empty to fetch Debian's tarball.")
  endif()
  foreach(f version_liggghts.txt pair_gran.h granular_pair_style.h fix_contact_history.cpp)
    if(NOT EXISTS "${tree}/src/${f}")
      message(FATAL_ERROR
        "meltable: ${how} '${tree}' lacks src/${f}: it is not a LIGGGHTS-PUBLIC 3.8.x tree.\n"
        "Fix: use a LIGGGHTS-PUBLIC 3.8.0 checkout, or leave LIGGGHTS_SOURCE_DIR empty.")
    endif()
  endforeach()
  file(READ "${tree}/src/version_liggghts.txt" _v)
  string(STRIP "${_v}" _v)
  if(NOT _v STREQUAL "3.8.0")
    message(FATAL_ERROR
      "meltable: ${how} '${tree}' is LIGGGHTS version '${_v}', the package needs 3.8.0.\n"
      "Fix: check out the 3.8.0 release, or leave LIGGGHTS_SOURCE_DIR empty to fetch it.")
  endif()
endfunction()

function(_meltable_verify_tarball file out_ok)
  file(SHA256 "${file}" _h)
  if(_h STREQUAL "${LIGGGHTS_TARBALL_SHA256}")
    set(${out_ok} TRUE PARENT_SCOPE)
  else()
    set(${out_ok} FALSE PARENT_SCOPE)
    set(_meltable_bad_hash "${_h}" PARENT_SCOPE)
  endif()
endfunction()

if(NOT LIGGGHTS_SOURCE_DIR STREQUAL "")
  get_filename_component(_tree "${LIGGGHTS_SOURCE_DIR}" ABSOLUTE)
  _meltable_check_tree("${_tree}" "LIGGGHTS_SOURCE_DIR")
  set(LIGGGHTS_PRISTINE_SRC "${_tree}/src")
  message(STATUS "meltable: LIGGGHTS sources from ${_tree} (read-only)")
else()
  if(NOT LIGGGHTS_TARBALL STREQUAL "")
    set(_tarball "${LIGGGHTS_TARBALL}")
    if(NOT EXISTS "${_tarball}")
      message(FATAL_ERROR "meltable: LIGGGHTS_TARBALL '${_tarball}' does not exist.\n"
        "Fix: give the path of ${LIGGGHTS_TARBALL_NAME}, or leave LIGGGHTS_TARBALL empty to download it.")
    endif()
  else()
    set(_tarball "${LIGGGHTS_CACHE_DIR}/${LIGGGHTS_TARBALL_NAME}")
  endif()

  if(EXISTS "${_tarball}")
    _meltable_verify_tarball("${_tarball}" _ok)
    if(NOT _ok)
      message(FATAL_ERROR
        "meltable: '${_tarball}' has SHA-256 ${_meltable_bad_hash}, "
        "expected ${LIGGGHTS_TARBALL_SHA256}: it is not Debian's LIGGGHTS 3.8.0 tarball "
        "(corrupt or a different file).\n"
        "Fix: delete it (it is fetched again) or give the right file with -DLIGGGHTS_TARBALL=<path>.")
    endif()
  else()
    file(MAKE_DIRECTORY "${LIGGGHTS_CACHE_DIR}")
    set(_got FALSE)
    set(_errors "")
    foreach(_url IN LISTS LIGGGHTS_TARBALL_URLS)
      message(STATUS "meltable: downloading ${_url}")
      file(DOWNLOAD "${_url}" "${_tarball}.part" STATUS _st TIMEOUT 300 INACTIVITY_TIMEOUT 60)
      list(GET _st 0 _code)
      if(_code EQUAL 0)
        _meltable_verify_tarball("${_tarball}.part" _ok)
        if(_ok)
          file(RENAME "${_tarball}.part" "${_tarball}")
          set(_got TRUE)
          break()
        endif()
        string(APPEND _errors "\n  ${_url}: wrong SHA-256 ${_meltable_bad_hash}")
      else()
        list(GET _st 1 _msg)
        string(APPEND _errors "\n  ${_url}: ${_msg}")
      endif()
      file(REMOVE "${_tarball}.part")
    endforeach()
    if(NOT _got)
      message(FATAL_ERROR
        "meltable: could not obtain the LIGGGHTS 3.8.0 source tarball (no network?):${_errors}\n"
        "Fix: connect to the network, or copy ${LIGGGHTS_TARBALL_NAME} "
        "(SHA-256 ${LIGGGHTS_TARBALL_SHA256}) to ${LIGGGHTS_CACHE_DIR}/, "
        "or pass -DLIGGGHTS_TARBALL=<file> or -DLIGGGHTS_SOURCE_DIR=<your 3.8.0 tree>.")
    endif()
  endif()

  # Unpack once per tarball hash into the build tree.
  set(_unpack "${CMAKE_BINARY_DIR}/_deps/liggghts")
  set(_stamp "${_unpack}/.unpacked-${LIGGGHTS_TARBALL_SHA256}")
  if(NOT EXISTS "${_stamp}")
    file(REMOVE_RECURSE "${_unpack}")
    file(MAKE_DIRECTORY "${_unpack}")
    message(STATUS "meltable: unpacking ${_tarball}")
    file(ARCHIVE_EXTRACT INPUT "${_tarball}" DESTINATION "${_unpack}" PATTERNS "LIGGGHTS-PUBLIC-3.8.0/src/*")
    file(TOUCH "${_stamp}")
  endif()
  _meltable_check_tree("${_unpack}/LIGGGHTS-PUBLIC-3.8.0" "the unpacked tarball")
  set(LIGGGHTS_PRISTINE_SRC "${_unpack}/LIGGGHTS-PUBLIC-3.8.0/src")
  message(STATUS "meltable: LIGGGHTS sources from ${_tarball}")
endif()
