# FindConcordSuiteSparse — the parts of SuiteSparse Concord uses.
#
# Debian bookworm's SuiteSparse 5.12 ships neither a CMake package nor a .pc
# file (headers in /usr/include/suitesparse), so Concord carries this module
# and installs it beside concordConfig.cmake for consumers.
#
# Imported targets: SuiteSparse::CHOLMOD, SuiteSparse::LDL, SuiteSparse::AMD,
# SuiteSparse::CAMD, SuiteSparse::COLAMD, SuiteSparse::CCOLAMD, SuiteSparse::Config.
include(FindPackageHandleStandardArgs)

find_path(ConcordSuiteSparse_INCLUDE_DIR NAMES cholmod.h PATH_SUFFIXES suitesparse)

set(_concord_ss_components Config AMD CAMD COLAMD CCOLAMD CHOLMOD LDL)
set(_concord_ss_lib_Config suitesparseconfig)
set(_concord_ss_lib_AMD amd)
set(_concord_ss_lib_CAMD camd)
set(_concord_ss_lib_COLAMD colamd)
set(_concord_ss_lib_CCOLAMD ccolamd)
set(_concord_ss_lib_CHOLMOD cholmod)
set(_concord_ss_lib_LDL ldl)
set(_concord_ss_required ConcordSuiteSparse_INCLUDE_DIR)
foreach(c IN LISTS _concord_ss_components)
  find_library(ConcordSuiteSparse_${c}_LIBRARY NAMES ${_concord_ss_lib_${c}})
  list(APPEND _concord_ss_required ConcordSuiteSparse_${c}_LIBRARY)
endforeach()

find_package_handle_standard_args(ConcordSuiteSparse REQUIRED_VARS ${_concord_ss_required})

if(ConcordSuiteSparse_FOUND)
  foreach(c IN LISTS _concord_ss_components)
    if(NOT TARGET SuiteSparse::${c})
      add_library(SuiteSparse::${c} UNKNOWN IMPORTED)
      set_target_properties(SuiteSparse::${c} PROPERTIES
        IMPORTED_LOCATION "${ConcordSuiteSparse_${c}_LIBRARY}"
        INTERFACE_INCLUDE_DIRECTORIES "${ConcordSuiteSparse_INCLUDE_DIR}")
      if(NOT c STREQUAL "Config")
        set_property(TARGET SuiteSparse::${c} APPEND PROPERTY INTERFACE_LINK_LIBRARIES SuiteSparse::Config)
      endif()
    endif()
  endforeach()
  set_property(TARGET SuiteSparse::CHOLMOD APPEND PROPERTY INTERFACE_LINK_LIBRARIES
               SuiteSparse::AMD SuiteSparse::CAMD SuiteSparse::COLAMD SuiteSparse::CCOLAMD)
endif()
mark_as_advanced(ConcordSuiteSparse_INCLUDE_DIR)
