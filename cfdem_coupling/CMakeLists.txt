# nearbedFoam against the distribution's OpenFOAM v1912.
#
# Debian's libopenfoam ships libraries but no headers.  The headers come from the matching
# source package, fetched and unpacked into the build tree at build time (only the src/
# directories listed in NEARBED_OPENFOAM_SRC_DIRS), and the code is compiled with the flags
# of the distribution's wmake build (rules linux64Gcc, WM_DP, WM_LABEL_SIZE=32, Opt).
#
# Standalone:  cmake -S cfdem_coupling -B /tmp/foambuild -G Ninja && cmake --build /tmp/foambuild
#              ctest --test-dir /tmp/foambuild -L foam

cmake_minimum_required(VERSION 3.18)
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  project(nearbed_cfdem LANGUAGES CXX)
  enable_testing()
  set(NEARBED_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/..")
else()
  set(NEARBED_ROOT "${PROJECT_SOURCE_DIR}")
endif()
get_filename_component(NEARBED_ROOT "${NEARBED_ROOT}" ABSOLUTE)

# --- OpenFOAM installation ---------------------------------------------------------------------
execute_process(
  COMMAND dpkg-query -W -f=\${source:Version} libopenfoam
  OUTPUT_VARIABLE _of_version RESULT_VARIABLE _of_rc ERROR_QUIET OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT _of_rc EQUAL 0 OR _of_version STREQUAL "")
  message(FATAL_ERROR "libopenfoam is not installed (run scripts/install_deps.sh)")
endif()
set(NEARBED_OPENFOAM_VERSION "${_of_version}" CACHE STRING
    "Debian source version of OpenFOAM whose headers are fetched (must match libopenfoam)")
if(NOT NEARBED_OPENFOAM_VERSION MATCHES "^1912\\.")
  message(FATAL_ERROR "nearbedFoam targets OpenFOAM v1912, found ${NEARBED_OPENFOAM_VERSION}")
endif()

find_library(OPENFOAM_LIB OpenFOAM PATHS /usr/lib/openfoam /usr/lib NO_DEFAULT_PATH)
if(NOT OPENFOAM_LIB)
  message(FATAL_ERROR "libOpenFOAM.so not found (dpkg -L libopenfoam)")
endif()
get_filename_component(OPENFOAM_LIB_DIR "${OPENFOAM_LIB}" DIRECTORY)
set(NEARBED_WM_PROJECT_DIR "/usr/share/openfoam" CACHE PATH
    "WM_PROJECT_DIR for running the solvers (the packaged etc/ lives there)")
message(STATUS "OpenFOAM ${NEARBED_OPENFOAM_VERSION}: libraries in ${OPENFOAM_LIB_DIR}")

# --- headers from the source package -----------------------------------------------------------
set(NEARBED_OPENFOAM_SRC_DIRS OpenFOAM OSspecific/POSIX finiteVolume meshTools)
set(NEARBED_OPENFOAM_DOWNLOAD_DIR "${CMAKE_BINARY_DIR}/_downloads/openfoam" CACHE PATH
    "Where the OpenFOAM source package is downloaded (reused when present)")
set(_of_dest "${CMAKE_CURRENT_BINARY_DIR}/openfoam-src")
set(_of_stamp "${_of_dest}/headers.stamp")
add_custom_command(
  OUTPUT "${_of_stamp}"
  COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/cmake/fetch_openfoam_headers.sh"
          "${_of_dest}" "${NEARBED_OPENFOAM_DOWNLOAD_DIR}" "${NEARBED_OPENFOAM_VERSION}"
          "${_of_stamp}" ${NEARBED_OPENFOAM_SRC_DIRS}
  DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/cmake/fetch_openfoam_headers.sh"
  COMMENT "Fetching OpenFOAM ${NEARBED_OPENFOAM_VERSION} headers from the source package"
  USES_TERMINAL
  VERBATIM)
add_custom_target(openfoam_headers DEPENDS "${_of_stamp}")

set(_of_inc
  "${_of_dest}/OpenFOAM/src/OpenFOAM/lnInclude"
  "${_of_dest}/OpenFOAM/src/OSspecific/POSIX/lnInclude"
  "${_of_dest}/OpenFOAM/src/finiteVolume/lnInclude"
  "${_of_dest}/OpenFOAM/src/meshTools/lnInclude")

# --- compile and link rules of the distribution's wmake build ----------------------------------
# wmake/rules/General/general (GFLAGS), General/Gcc/c++, linux64Gcc/c++ and c++Opt.  CMake's own
# per-configuration flags are cleared in this directory: Release would add -DNDEBUG, which
# wmake's Opt does not, and the OpenFOAM headers must see the same macros as the libraries.
foreach(_cfg "" _DEBUG _RELEASE _RELWITHDEBINFO _MINSIZEREL)
  set(CMAKE_CXX_FLAGS${_cfg} "")
endforeach()
set(NEARBED_FOAM_EXTRA_CXXFLAGS "" CACHE STRING
    "Extra flags for the OpenFOAM targets (the role of FOAM_EXTRA_CXXFLAGS)")
separate_arguments(_of_extra UNIX_COMMAND "${NEARBED_FOAM_EXTRA_CXXFLAGS}")
set(NEARBED_FOAM_DEFINITIONS OPENFOAM=1912 WM_DP WM_LABEL_SIZE=32 NoRepository)
set(NEARBED_FOAM_CXXFLAGS
  -pthread
  -Wall -Wextra -Wold-style-cast -Wnon-virtual-dtor -Wno-unused-parameter
  -Wno-invalid-offsetof -Wno-attributes -Wno-unknown-pragmas
  -O3 -ftemplate-depth-100 -fPIC ${_of_extra})
# wmake's LINKEXE: keep every listed library NEEDED; libOpenFOAM relies on libPstream (MPI)
# being loaded by the executable.
set(NEARBED_FOAM_LINK_PREFIX -pthread -Wl,--add-needed -Wl,--no-as-needed)

find_program(CCACHE_PROGRAM ccache)

# nearbed_openfoam_app(NAME [LIBRARY] SOURCES files... INCLUDES dirs... LIBS libs...): an OpenFOAM
# application, or (LIBRARY) a shared library whose include directories and libraries its users get
function(nearbed_openfoam_app name)
  cmake_parse_arguments(A "LIBRARY" "" "SOURCES;INCLUDES;LIBS" ${ARGN})
  if(A_LIBRARY)
    add_library(${name} SHARED ${A_SOURCES})
    set(_scope PUBLIC)
  else()
    add_executable(${name} ${A_SOURCES})
    set(_scope PRIVATE)
  endif()
  add_dependencies(${name} openfoam_headers)
  set_target_properties(${name} PROPERTIES CXX_STANDARD 11 CXX_STANDARD_REQUIRED ON
                        CXX_EXTENSIONS OFF RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
  if(CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
    set_target_properties(${name} PROPERTIES CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
  endif()
  # the definitions fix OpenFOAM's types (WM_DP, WM_LABEL_SIZE): a library's users need them too
  target_compile_definitions(${name} ${_scope} ${NEARBED_FOAM_DEFINITIONS})
  target_compile_options(${name} PRIVATE ${NEARBED_FOAM_CXXFLAGS})
  target_include_directories(${name} ${_scope} ${A_INCLUDES} ${_of_inc})
  target_link_directories(${name} ${_scope} "${OPENFOAM_LIB_DIR}")
  target_link_options(${name} ${_scope} ${NEARBED_FOAM_LINK_PREFIX})
  target_link_libraries(${name} ${_scope} ${A_LIBS} OpenFOAM Pstream dl m)
endfunction()

# --- the coupling -------------------------------------------------------------------------------
# liggghtsLink is the only file with LIGGGHTS headers: compiled with LIGGGHTS' include paths, not
# OpenFOAM's; sparseExchange is plain MPI. Both without MPI's C++ bindings.
set(_coupling "${CMAKE_CURRENT_SOURCE_DIR}/coupling")
if(NOT TARGET liggghts)
  message(FATAL_ERROR "nearbedFoam links the fork's LIGGGHTS: configure from the top-level CMakeLists.txt")
endif()
add_library(nearbed_dem_link OBJECT
  "${_coupling}/liggghtsLink/liggghtsLink.cpp"
  "${_coupling}/sparseExchange/sparseExchange.cpp")
target_include_directories(nearbed_dem_link PUBLIC "${_coupling}/liggghtsLink" "${_coupling}/sparseExchange")
target_compile_definitions(nearbed_dem_link PUBLIC OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
target_compile_options(nearbed_dem_link PRIVATE -O2 -Wall)
set_target_properties(nearbed_dem_link PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(nearbed_dem_link PRIVATE liggghts_obj)
target_link_libraries(nearbed_dem_link PUBLIC MPI::MPI_C)
if(CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set_target_properties(nearbed_dem_link PROPERTIES CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

set(NEARBED_COUPLING_SOURCES
  "${_coupling}/particleLocator/particleLocator.C"
  "${_coupling}/particleExchange/particleExchange.C"
  "${_coupling}/voidFractionModels/voidFractionModel/voidFractionModel.C"
  "${_coupling}/voidFractionModels/centre/centreVoidFraction.C"
  "${_coupling}/voidFractionModels/divided/dividedVoidFraction.C"
  "${_coupling}/voidFractionModels/solidVolume/solidVolume.C"
  "${_coupling}/voidFractionModels/solidVolume/particleShares.C"
  "${_coupling}/particleFilter/particleFilter.C"
  "${_coupling}/particleInputs/fluidVelocity.C"
  "${_coupling}/particleInputs/particleVoidFraction.C"
  "${_coupling}/particleInputs/pressureGradientForce.C"
  "${_coupling}/particleInputs/particleInterpolation.C"
  "${_coupling}/inputChecks/demScript.C"
  "${_coupling}/inputChecks/particleChecks.C"
  "${_coupling}/inputChecks/stopIfAny.C"
  "${_coupling}/bedElevationModels/bedElevationModel.C"
  "${_coupling}/bedElevationModels/voidFractionCrossing.C"
  "${_coupling}/momentumSourceModels/momentumSourceModel.C"
  "${_coupling}/recordSegments/recordSegments.C"
  "${_coupling}/couplingDiagnostics/couplingDiagnostics.C"
  "${_coupling}/couplingSettings/couplingSettings.C"
  "${_coupling}/nearbedCoupling/nearbedCoupling.C")
set(NEARBED_COUPLING_INCLUDES
  "${_coupling}/inputChecks"
  "${_coupling}/coupledParticles" "${_coupling}/particleLocator" "${_coupling}/particleExchange"
  "${_coupling}/voidFractionModels/voidFractionModel" "${_coupling}/voidFractionModels/centre"
  "${_coupling}/voidFractionModels/divided" "${_coupling}/voidFractionModels/solidVolume"
  "${_coupling}/particleInputs"
  "${_coupling}/bedElevationModels" "${_coupling}/momentumSourceModels"
  "${_coupling}/nearbedCoupling" "${_coupling}/liggghtsLink" "${_coupling}/sparseExchange"
  "${_coupling}/recordSegments" "${_coupling}/fluidDrive" "${_coupling}/couplingDiagnostics"
  "${_coupling}/couplingSettings" "${_coupling}/particleFilter"
  "${NEARBED_ROOT}/liggghts_src")

# libnearbedCoupling: the coupling, which includes nothing of the solver; linked by nearbedFoam
# and by the coupling's unit tests (tests/unit)
nearbed_openfoam_app(nearbedCoupling LIBRARY
  SOURCES ${NEARBED_COUPLING_SOURCES} $<TARGET_OBJECTS:nearbed_dem_link>
  INCLUDES ${NEARBED_COUPLING_INCLUDES}
  LIBS finiteVolume meshTools $<TARGET_FILE:liggghts> MPI::MPI_C)
# the library file only: LIGGGHTS' include paths (its memory.h, error.h ...) stay out of OpenFOAM's
add_dependencies(nearbedCoupling liggghts)
set_target_properties(nearbedCoupling PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/lib"
                      BUILD_RPATH "${CMAKE_BINARY_DIR}/lib")
target_compile_definitions(nearbedCoupling PUBLIC OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)

nearbed_openfoam_app(nearbedFoam
  SOURCES nearbedFoam/nearbedFoam.C nearbedFoam/channelDrive/channelDrive.C
  INCLUDES "${CMAKE_CURRENT_SOURCE_DIR}/nearbedFoam" "${CMAKE_CURRENT_SOURCE_DIR}/nearbedFoam/channelDrive"
  LIBS nearbedCoupling finiteVolume meshTools MPI::MPI_C)
set_target_properties(nearbedFoam PROPERTIES BUILD_RPATH "${CMAKE_BINARY_DIR}/lib"
                      RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/libexec")
# <build>/bin/nearbedFoam: the program behind a check of WM_PROJECT_DIR, which OpenFOAM needs
# before the program's own code runs
set(NEARBEDFOAM_PROGRAM "${CMAKE_BINARY_DIR}/libexec/nearbedFoam")
configure_file(nearbedFoam/nearbedFoam.sh.in "${CMAKE_BINARY_DIR}/bin/nearbedFoam" @ONLY
               FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE
                                WORLD_READ WORLD_EXECUTE)
target_compile_definitions(nearbedFoam PRIVATE OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)

# --- tests (label foam) ------------------------------------------------------------------------
set(NEARBED_PYTHON "/usr/bin/python3" CACHE FILEPATH "Python used by the tests and scripts")
if(EXISTS "${NEARBED_ROOT}/tests/foam/CMakeLists.txt")
  add_subdirectory("${NEARBED_ROOT}/tests/foam" "${CMAKE_CURRENT_BINARY_DIR}/tests_foam")
endif()
