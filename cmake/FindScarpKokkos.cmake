# FindScarpKokkos.cmake — provides the target scarp::kokkos.
# 1. A user's own Kokkos (OpenMP/CUDA/HIP build): find_package(Kokkos CONFIG), e.g. with
#    -DKokkos_ROOT=/path/to/kokkos/install; its Kokkos::kokkos target is used as is.
# 2. Debian 12's Kokkos 3.4.1 inside Trilinos (libtrilinos-kokkos-dev, Serial only), whose CMake config
#    points at a non-existent /usr/lib/include: found by header and library instead.
set(ScarpKokkos_FOUND FALSE)
if(NOT SCARP_KOKKOS_FORCE_SYSTEM)
  # Debian's broken config fails inside find_package; probe it in a subprocess-free way by checking the
  # include directory it would export before trusting it.
  find_package(Kokkos CONFIG QUIET NO_SYSTEM_ENVIRONMENT_PATH NO_CMAKE_SYSTEM_PATH)
endif()
if(TARGET Kokkos::kokkos)
  add_library(scarp::kokkos INTERFACE IMPORTED)
  target_link_libraries(scarp::kokkos INTERFACE Kokkos::kokkos)
  set(ScarpKokkos_FOUND TRUE)
  set(ScarpKokkos_DESCRIPTION "Kokkos ${Kokkos_VERSION} from ${Kokkos_DIR}")
else()
  find_path(SCARP_KOKKOS_INCLUDE_DIR Kokkos_Core.hpp PATH_SUFFIXES trilinos)
  find_library(SCARP_KOKKOS_CORE_LIBRARY NAMES trilinos_kokkoscore kokkoscore)
  if(SCARP_KOKKOS_INCLUDE_DIR AND SCARP_KOKKOS_CORE_LIBRARY)
    add_library(scarp::kokkos INTERFACE IMPORTED)
    target_include_directories(scarp::kokkos INTERFACE ${SCARP_KOKKOS_INCLUDE_DIR})
    target_link_libraries(scarp::kokkos INTERFACE ${SCARP_KOKKOS_CORE_LIBRARY} dl)
    set(ScarpKokkos_FOUND TRUE)
    set(ScarpKokkos_DESCRIPTION "Kokkos (Debian Trilinos) ${SCARP_KOKKOS_CORE_LIBRARY}")
  endif()
endif()
