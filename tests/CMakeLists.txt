# Unit tests (GoogleTest) and LIGGGHTS run tests (pytest), all through ctest.
find_package(GTest REQUIRED)

add_executable(test_drag_law unit/test_drag_law.cpp)
target_include_directories(test_drag_law PRIVATE ${PROJECT_SOURCE_DIR}/liggghts_src)
target_link_libraries(test_drag_law PRIVATE GTest::gtest_main)
gtest_discover_tests(test_drag_law PROPERTIES LABELS "unit")

add_executable(test_lubrication_law unit/test_lubrication_law.cpp)
target_include_directories(test_lubrication_law PRIVATE ${PROJECT_SOURCE_DIR}/liggghts_src)
target_link_libraries(test_lubrication_law PRIVATE GTest::gtest_main)
gtest_discover_tests(test_lubrication_law PROPERTIES LABELS "unit")

add_executable(test_suspension_law unit/test_suspension_law.cpp)
target_include_directories(test_suspension_law PRIVATE ${PROJECT_SOURCE_DIR}/liggghts_src)
target_link_libraries(test_suspension_law PRIVATE GTest::gtest_main)
gtest_discover_tests(test_suspension_law PROPERTIES LABELS "unit")

add_executable(test_drag_batch unit/test_drag_batch.cpp
               ${PROJECT_SOURCE_DIR}/liggghts_src/nearbed_drag_batch.cpp
               ${PROJECT_SOURCE_DIR}/liggghts_src/nearbed_drag_batch_avx2.cpp)
set_source_files_properties(${PROJECT_SOURCE_DIR}/liggghts_src/nearbed_drag_batch_avx2.cpp
                            PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma")
target_include_directories(test_drag_batch PRIVATE ${PROJECT_SOURCE_DIR}/liggghts_src)
target_compile_options(test_drag_batch PRIVATE -O2)
target_link_libraries(test_drag_batch PRIVATE GTest::gtest_main mvec)
gtest_discover_tests(test_drag_batch PROPERTIES LABELS "unit")

add_executable(test_stability unit/test_stability.cpp
               ${PROJECT_SOURCE_DIR}/liggghts_src/nearbed_stability.cpp)
target_include_directories(test_stability PRIVATE ${PROJECT_SOURCE_DIR}/liggghts_src)
target_link_libraries(test_stability PRIVATE GTest::gtest_main)
gtest_discover_tests(test_stability PROPERTIES LABELS "unit")

# The bed-surface estimator reduces over MPI: its test has its own main with MPI_Init.
add_executable(test_bed_surface unit/test_bed_surface.cpp
               ${PROJECT_SOURCE_DIR}/liggghts_src/nearbed_bed_surface.cpp)
target_include_directories(test_bed_surface PRIVATE ${PROJECT_SOURCE_DIR}/liggghts_src)
target_link_libraries(test_bed_surface PRIVATE GTest::gtest MPI::MPI_CXX)
add_test(NAME unit.bed_surface COMMAND test_bed_surface)
add_test(NAME unit.bed_surface.np2
         COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2 ${MPIEXEC_PREFLAGS}
                 $<TARGET_FILE:test_bed_surface>)
set_tests_properties(unit.bed_surface unit.bed_surface.np2 PROPERTIES LABELS "unit"
                     ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")

# The coupling's pieces through libnearbedCoupling: the sparse exchange (1 and 2 ranks), the
# spherical caps of the divided void fraction and the particle locator on a blockMesh mesh.
if(TARGET nearbedCoupling)
  add_executable(test_sparse_exchange unit/test_sparse_exchange.cpp)
  target_link_libraries(test_sparse_exchange PRIVATE nearbedCoupling GTest::gtest MPI::MPI_CXX)
  set_target_properties(test_sparse_exchange PROPERTIES BUILD_RPATH ${CMAKE_BINARY_DIR}/lib)
  add_test(NAME unit.sparse_exchange COMMAND test_sparse_exchange)
  add_test(NAME unit.sparse_exchange.np2
           COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2 ${MPIEXEC_PREFLAGS}
                   $<TARGET_FILE:test_sparse_exchange>)
  add_test(NAME unit.sparse_exchange.np3
           COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 3 ${MPIEXEC_PREFLAGS}
                   $<TARGET_FILE:test_sparse_exchange>)
  add_executable(test_coupling_geometry unit/test_coupling_geometry.cpp)
  target_link_libraries(test_coupling_geometry PRIVATE nearbedCoupling GTest::gtest MPI::MPI_CXX)
  target_compile_options(test_coupling_geometry PRIVATE -Wno-deprecated-declarations -Wno-attributes)
  set_target_properties(test_coupling_geometry PROPERTIES BUILD_RPATH ${CMAKE_BINARY_DIR}/lib)
  add_test(NAME unit.coupling_geometry COMMAND test_coupling_geometry)
  set_tests_properties(unit.sparse_exchange unit.sparse_exchange.np2 unit.sparse_exchange.np3
                       unit.coupling_geometry PROPERTIES LABELS "unit"
                       ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1;WM_PROJECT_DIR=${NEARBED_WM_PROJECT_DIR}")
endif()

# Runs a LIGGGHTS script as the coupling does, calling fix nearbed/drag's begin_input_update() and
# end_input_update() where the script says (liggghts/test_schemes.py).
add_executable(nearbed_input_update_driver liggghts/input_update_driver.cpp)
target_link_libraries(nearbed_input_update_driver PRIVATE liggghts)
set_target_properties(nearbed_input_update_driver PROPERTIES BUILD_RPATH ${CMAKE_BINARY_DIR}/lib)

# The environment of the pytest runs: the programs of this build.  nearbedlib/environment.py
# finds them from these variables and adds what Open MPI (as root) and OpenFOAM need at run time.
set(NEARBED_TEST_ENV
    "NEARBED_BUILD_DIR=${CMAKE_BINARY_DIR}"
    "NEARBED_LIGGGHTS=${NEARBED_LIGGGHTS_EXE}"
    "NEARBED_DRAG_LIB=$<TARGET_FILE:nearbed_drag>"
    "NEARBED_MPIEXEC=${MPIEXEC_EXECUTABLE}"
    "NEARBED_INPUT_UPDATE_DRIVER=$<TARGET_FILE:nearbed_input_update_driver>"
    "PYTHONDONTWRITEBYTECODE=1")
if(TARGET nearbedFoam)
  list(APPEND NEARBED_TEST_ENV "NEARBEDFOAM=${CMAKE_BINARY_DIR}/bin/nearbedFoam"
       "WM_PROJECT_DIR=${NEARBED_WM_PROJECT_DIR}")
endif()

# LIGGGHTS runs of fix nearbed/drag: one ctest entry per pytest file.
file(GLOB LIGGGHTS_RUN_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/liggghts/test_*.py)
foreach(_t ${LIGGGHTS_RUN_TESTS})
  get_filename_component(_name ${_t} NAME_WE)
  string(REPLACE "test_" "" _name ${_name})
  add_test(NAME liggghts.${_name}
           COMMAND ${NEARBED_PYTHON} -m pytest -q -p no:cacheprovider ${_t}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/liggghts)
  set_tests_properties(liggghts.${_name} PROPERTIES LABELS "liggghts" TIMEOUT 300
                       ENVIRONMENT "${NEARBED_TEST_ENV}")
endforeach()

# Python tools of scripts/: one ctest entry per pytest file.
file(GLOB PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
foreach(_t ${PYTHON_TESTS})
  get_filename_component(_name ${_t} NAME_WE)
  string(REPLACE "test_" "" _name ${_name})
  set(_select "")
  if(_name STREQUAL "case_copies" AND NOT TARGET nearbedFoam)
    set(_select -k "not open_channel")   # no nearbedFoam in this build
  endif()
  add_test(NAME python.${_name}
           COMMAND ${NEARBED_PYTHON} -m pytest -q -p no:cacheprovider ${_select} ${_t})
  set_tests_properties(python.${_name} PROPERTIES LABELS "python" TIMEOUT 120
                       ENVIRONMENT "${NEARBED_TEST_ENV}")
endforeach()

# Coupled runs of nearbedFoam with the fork's LIGGGHTS: one ctest entry per pytest file.
if(TARGET nearbedFoam)
  file(GLOB COUPLING_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/coupling/test_*.py)
  foreach(_t ${COUPLING_TESTS})
    get_filename_component(_name ${_t} NAME_WE)
    string(REPLACE "test_" "" _name ${_name})
    add_test(NAME coupling.${_name}
             COMMAND ${NEARBED_PYTHON} -m pytest -q -p no:cacheprovider -s ${_t}
                     --basetemp ${CMAKE_CURRENT_BINARY_DIR}/tmp_coupling_${_name})
    set_tests_properties(coupling.${_name} PROPERTIES LABELS "coupling" TIMEOUT 600
                         ENVIRONMENT "${NEARBED_TEST_ENV}")
  endforeach()
endif()

# Resolved-sphere reference (needs the OpenFOAM part for WM_PROJECT_DIR).
if(NEARBED_WITH_FOAM AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/resolved/CMakeLists.txt)
  add_subdirectory(resolved)
endif()
