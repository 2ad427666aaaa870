# FindCHOLMOD: SuiteSparse 5.x (Debian) ships neither a CMake config nor a .pc
# for CHOLMOD, so locate header and libraries by hand.
# Defines CHOLMOD::CHOLMOD (cholmod + its SuiteSparse siblings + METIS + BLAS/LAPACK).
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
find_library(CHOLMOD_LIBRARY cholmod)
find_library(SUITESPARSE_CONFIG_LIBRARY suitesparseconfig)
find_library(METIS_LIBRARY metis)
foreach(lib amd camd colamd ccolamd)
  string(TOUPPER ${lib} LIB)
  find_library(${LIB}_LIBRARY ${lib})
endforeach()
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(CHOLMOD REQUIRED_VARS
  CHOLMOD_LIBRARY CHOLMOD_INCLUDE_DIR SUITESPARSE_CONFIG_LIBRARY METIS_LIBRARY)
if(CHOLMOD_FOUND AND NOT TARGET CHOLMOD::CHOLMOD)
  find_package(BLAS QUIET)
  find_package(LAPACK QUIET)
  add_library(CHOLMOD::CHOLMOD UNKNOWN IMPORTED)
  set(_deps ${SUITESPARSE_CONFIG_LIBRARY} ${METIS_LIBRARY})
  foreach(L AMD CAMD COLAMD CCOLAMD)
    if(${L}_LIBRARY)
      list(APPEND _deps ${${L}_LIBRARY})
    endif()
  endforeach()
  if(LAPACK_FOUND)
    list(APPEND _deps ${LAPACK_LIBRARIES})
  endif()
  if(BLAS_FOUND)
    list(APPEND _deps ${BLAS_LIBRARIES})
  endif()
  set_target_properties(CHOLMOD::CHOLMOD PROPERTIES
    IMPORTED_LOCATION "${CHOLMOD_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${CHOLMOD_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES "${_deps}")
endif()
mark_as_advanced(CHOLMOD_INCLUDE_DIR CHOLMOD_LIBRARY SUITESPARSE_CONFIG_LIBRARY METIS_LIBRARY)
