include(GoogleTest)

# A GoogleTest binary for one module (design.md: tests/unit/<module>/, label `unit`).
function(freeflight_unit_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    FREEFLIGHT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    FREEFLIGHT_BINARY="$<TARGET_FILE:freeflight>"
    FREEFLIGHT_TEST_TMP="${PROJECT_BINARY_DIR}/test-tmp")
  if(NOT T_LABELS)
    set(T_LABELS unit)
  endif()
  set(env "")
  if(CMAKE_BUILD_TYPE STREQUAL "asan" AND NOT T_LABELS STREQUAL "unit")
    # The executable starts Open MPI, whose dlopen'ed components leak at exit (outside our code, and
    # reported as "<unknown module>", which LeakSanitizer cannot suppress by name). The unit tests and
    # the fuzzer keep leak detection on for our code.
    set(env ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
  endif()
  gtest_discover_tests(${name} PROPERTIES LABELS "${T_LABELS}" ${env} DISCOVERY_TIMEOUT 60)
endfunction()

freeflight_unit_test(unit_core
  SOURCES unit/core/test_text.cpp unit/core/test_progress.cpp unit/core/test_files.cpp unit/core/test_rotation.cpp
  LIBS freeflight::core)

freeflight_unit_test(unit_dynamics
  SOURCES unit/dynamics/test_rigid_body.cpp
  LIBS freeflight::dynamics)

freeflight_unit_test(unit_kinematics
  SOURCES unit/kinematics/test_kinematics.cpp
  LIBS freeflight::kinematics)

freeflight_unit_test(unit_aero
  SOURCES unit/aero/test_quasi_steady.cpp
  LIBS freeflight::aero)

freeflight_unit_test(unit_control
  SOURCES unit/control/test_cycle_controller.cpp
  LIBS freeflight::control)

freeflight_unit_test(unit_grid
  SOURCES unit/grid/test_grid.cpp
  LIBS freeflight::grid)

freeflight_unit_test(unit_flow
  SOURCES unit/flow/test_flux.cpp unit/flow/test_solver.cpp unit/flow/test_krylov.cpp unit/flow/test_anderson.cpp
  LIBS freeflight::flow)

freeflight_unit_test(unit_parallel
  SOURCES unit/parallel/test_tiles.cpp
  LIBS freeflight::parallel)

freeflight_unit_test(unit_overset
  SOURCES unit/overset/test_connectivity.cpp
  LIBS freeflight::overset)

freeflight_unit_test(unit_forces
  SOURCES unit/forces/test_surface.cpp
  LIBS freeflight::forces)

freeflight_unit_test(unit_config
  SOURCES unit/config/test_loader.cpp unit/config/test_cases.cpp unit/config/test_derived.cpp
  LIBS freeflight::config)

freeflight_unit_test(unit_app
  SOURCES unit/app/test_time_loop.cpp unit/app/test_flier_coupling.cpp unit/app/test_mass_correction.cpp
          unit/app/test_csv_resume.cpp unit/app/test_quasi_steady_flier.cpp unit/app/test_remesh.cpp unit/app/test_junction.cpp
  LIBS freeflight::app)

# The executable as a user runs it: exit codes and messages.
freeflight_unit_test(cli_tests
  SOURCES cli/test_cli.cpp
  LIBS freeflight::core
  LABELS cli)
add_dependencies(cli_tests freeflight)

# Snapshots and restart through the executable, at 1 and 2 ranks (label `cli`).
freeflight_unit_test(snapshot_tests
  SOURCES cli/test_snapshots.cpp
  LIBS freeflight::core
  LABELS cli)
target_compile_definitions(snapshot_tests PRIVATE FREEFLIGHT_MPIEXEC="${MPIEXEC_EXECUTABLE} --oversubscribe --allow-run-as-root")
add_dependencies(snapshot_tests freeflight)

# Published data at stated tolerances, through the executable (label `validation`).
freeflight_unit_test(validation_tests
  SOURCES validation/test_cavity.cpp validation/test_moving.cpp validation/test_overset.cpp validation/test_settling.cpp
          validation/test_stokes_wing.cpp
  LIBS freeflight::core
  LABELS validation)
add_dependencies(validation_tests freeflight)
freeflight_unit_test(validation_unsteady
  SOURCES validation/test_unsteady.cpp
  LIBS freeflight::flow
  LABELS validation)

# The same executable under mpiexec at 2 ranks (label `mpi`).
set(FREEFLIGHT_MPIEXEC ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2 --oversubscribe --allow-run-as-root)
add_test(NAME mpi_dry_run_2_ranks
  COMMAND ${CMAKE_COMMAND} -E env OMPI_MCA_rmaps_base_oversubscribe=1
          bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi/dry_run_agrees.sh ${PROJECT_BINARY_DIR}/test-tmp/mpi_dry_run
          ${MPIEXEC_EXECUTABLE} --oversubscribe --allow-run-as-root -- $<TARGET_FILE:freeflight>
          ${PROJECT_SOURCE_DIR}/cases/drosophila/case2.yaml)
add_test(NAME mpi_bad_case_2_ranks
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi/expect.sh 2 "must be > 0"
          ${FREEFLIGHT_MPIEXEC} $<TARGET_FILE:freeflight> ${PROJECT_SOURCE_DIR}/cases/drosophila/tethered.yaml
          --dry-run --set fluid.kinematic_viscosity=-1 --output ${PROJECT_BINARY_DIR}/test-tmp/mpi_bad)
set_tests_properties(mpi_dry_run_2_ranks mpi_bad_case_2_ranks PROPERTIES LABELS mpi TIMEOUT 120)
freeflight_unit_test(mpi_tests
  SOURCES mpi/test_decomposition.cpp mpi/test_overset_ranks.cpp
  LIBS freeflight::core
  LABELS mpi)
target_compile_definitions(mpi_tests PRIVATE FREEFLIGHT_MPIEXEC="${MPIEXEC_EXECUTABLE} --oversubscribe --allow-run-as-root")
add_dependencies(mpi_tests freeflight)
if(CMAKE_BUILD_TYPE STREQUAL "asan")
  set_tests_properties(mpi_dry_run_2_ranks mpi_bad_case_2_ranks
                       PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
endif()

# The README's "Running" commands as written, on small cases (label `cli`).
add_test(NAME readme_commands
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/readme_commands.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}
          ${PROJECT_BINARY_DIR}/test-tmp/readme_commands ${MPIEXEC_EXECUTABLE})
set_tests_properties(readme_commands PROPERTIES LABELS cli TIMEOUT 300)

# The cluster scripts with sbatch replaced by a stub that runs each job here (label `cli`).
add_test(NAME cluster_scripts_slurm_stub
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cluster/slurm_stub.sh ${PROJECT_SOURCE_DIR} $<TARGET_FILE:freeflight>
          ${PROJECT_BINARY_DIR}/test-tmp/cluster_stub)
set_tests_properties(cluster_scripts_slurm_stub PROPERTIES LABELS cli TIMEOUT 300)

# The fly-step benchmark's output format (a short run on the coarse demo grid; no timing is checked).
if(FREEFLIGHT_BENCH)
  add_test(NAME bench_fly_step_format
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bench_format.sh
            "^fly_step ranks=1 points=23587 seconds_per_step=[0-9.e+-]+ subiterations_median=[0-9.e+-]+ residual_drop_median=[0-9.e+-]+ div_max_median=[0-9.e+-]+ peak_rss_bytes_per_point=[0-9.e+-]+$"
            $<TARGET_FILE:bench_fly_step> --steps 2 --set flow.max_subiterations=5
            --set "grid.blocks[0].dims=[25,30,21]" --set "grid.blocks[1].dims=[17,17,7]"
            --set "grid.blocks[2].dims=[17,19,9]" --set "grid.blocks[3].dims=[17,19,9]")
  set_tests_properties(bench_fly_step_format PROPERTIES LABELS cli TIMEOUT 120)
endif()

# The plot scripts' --out forms and the README's glob of snapshots (Python: matplotlib, h5py from Debian).
add_test(NAME run_paper_coarse
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/run_paper.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
          ${PROJECT_BINARY_DIR}/test-tmp/run_paper)
set_tests_properties(run_paper_coarse PROPERTIES LABELS cli TIMEOUT 300)

add_test(NAME plot_scripts_out
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/plot_scripts.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
          ${PROJECT_BINARY_DIR}/test-tmp/plot_scripts)
set_tests_properties(plot_scripts_out PROPERTIES LABELS cli TIMEOUT 180)
