# The version as a header generated into the build folder (dssdem_version.hpp: dssdem::kVersion),
# for the targets that print or record it.
configure_file(dssdem_version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/dssdem_version.hpp @ONLY)
add_library(dssdem_version INTERFACE)
target_include_directories(dssdem_version INTERFACE ${CMAKE_CURRENT_BINARY_DIR}/generated)
# The build's description (dssdem_build.hpp: dssdem::kBuild: commit, compiler, native tuning), for
# `dssdem --version` and the Python module; rewritten at each build only when it changes.
add_custom_target(dssdem_build_info
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DOUT=${CMAKE_CURRENT_BINARY_DIR}/generated/dssdem_build.hpp
    "-DCOMPILER=${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}" -DNATIVE=${DSSDEM_NATIVE}
    -P ${PROJECT_SOURCE_DIR}/cmake/write_build_info.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/generated/dssdem_build.hpp
  COMMENT "dssdem: build description" VERBATIM)

# The layers as libraries: dem (the engine) <- dss (the lab test) <- results (its files) <- report,
# study <- cli (the program); io (generic formats) serves dem's users and results.
add_library(dssdem_dem
  dem/particles.cpp
  dem/material.cpp
  dem/walls.cpp
  dem/neighbor_list.cpp
  dem/simulation.cpp
  dem/time_step.cpp
  dem/diagnostics.cpp
  # The force pass (dem/pass/force_pass.hpp is what simulation.cpp uses of it).
  dem/pass/force_pass.cpp
  dem/pass/pass_runs.cpp
  dem/pass/pass_plan.cpp
  dem/pass/pass_thread.cpp
  dem/pass/pass_totals.cpp
  dem/pass/near_pairs.cpp
  dem/pass/pair_kernel.cpp
  dem/pass/wall_kernel.cpp
  dem/pass/ball_moves.cpp
  dem/pass/thread_balance.cpp
  dem/dense_packing.cpp
)
target_include_directories(dssdem_dem PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dssdem_dem PUBLIC OpenMP::OpenMP_CXX PRIVATE dssdem_warnings)
# No errno from sqrt: the contact kernels' square roots can then be SIMD instructions.
target_compile_options(dssdem_dem PRIVATE -fno-math-errno)

add_library(dssdem_dss
  dss/case_spec.cpp
  dss/scale.cpp
  dss/feasibility.cpp
  dss/grading.cpp
  dss/specimen.cpp
  dss/fabric.cpp
  dss/measurement_sphere.cpp
  dss/apparatus.cpp
  dss/cyclic.cpp
  dss/cycle_table.cpp
  dss/sample.cpp
  dss/summary.cpp
  dss/health_check.cpp
  dss/generate_stage.cpp
  dss/pluviation.cpp
  dss/pluviate_stage.cpp
  dss/consolidate_stage.cpp
  dss/shear_drive.cpp
  dss/cap_control.cpp
  dss/shear_stage.cpp
  dss/dss_run.cpp
)
target_link_libraries(dssdem_dss PUBLIC dssdem_dem fmt::fmt PRIVATE dssdem_warnings)

# io/: generic file formats (TOML reader, ball CSV, binary encoding, VTK XML, results folders,
# engine scenes); they know the engine, not the DSS test.
add_library(dssdem_io
  io/toml_reader.cpp
  io/ball_csv.cpp
  io/gradation_csv.cpp
  io/ball_csv_writer.cpp
  io/scene_config.cpp
  io/output_dir.cpp
  io/vtk_writer.cpp
  io/pvd_series.cpp
  io/binary_io.cpp
)
target_link_libraries(dssdem_io PUBLIC dssdem_dem PkgConfig::TOMLPP fmt::fmt PRIVATE dssdem_warnings)

# results/: the DSS test's files (case files, history, summary, log, checkpoints, force chains,
# lab data), written and read with io's formats.
add_library(dssdem_results
  results/force_chains.cpp
  results/lab_data.cpp
  results/case_config.cpp
  results/case_keys.cpp
  results/case_table.cpp
  results/given_specimen.cpp
  results/specimen_csv.cpp
  results/grading_files.cpp
  results/run_outputs.cpp
  results/checkpoint_codec.cpp
  results/checkpoint_store.cpp
  results/mode_summary.cpp
  results/run_recorder.cpp
)
target_link_libraries(dssdem_results PUBLIC dssdem_io dssdem_dss nlohmann_json::nlohmann_json
  PRIVATE dssdem_warnings)

# report/: the figures (through gnuplot) and the HTML page of `dssdem report`.
add_library(dssdem_report
  report/run_data.cpp
  report/fabric.cpp
  report/gnuplot.cpp
  report/figure_parts.cpp
  report/curve_figures.cpp
  report/seed_band.cpp
  report/band_figures.cpp
  report/mode_figures.cpp
  report/grading_figure.cpp
  report/chain_figures.cpp
  report/figures.cpp
  report/html.cpp
  report/report.cpp
)
target_link_libraries(dssdem_report PUBLIC dssdem_results PRIVATE dssdem_warnings)
target_link_libraries(dssdem_report PRIVATE dssdem_version)

# study/: studies of many runs (calibration against lab tests; the run pool of sweep and
# calibrate, local or over MPI ranks).
add_library(dssdem_study
  study/child_runs.cpp
  study/mpi_session.cpp
  study/run_pool.cpp
  study/seed_list.cpp
  study/seed_statistics.cpp
  study/sweep_ledger.cpp
  study/sweep_table.cpp
  study/case_variant.cpp
  study/calibration_spec.cpp
  study/misfit.cpp
  study/evaluation_table.cpp
  study/optimiser.cpp
  study/calibration.cpp
  study/calibration_report.cpp
)
target_link_libraries(dssdem_study PUBLIC dssdem_report PRIVATE ${DSSDEM_NLOPT_TARGET} dssdem_warnings)
if(DSSDEM_WITH_MPI)
  target_link_libraries(dssdem_study PRIVATE MPI::MPI_CXX)
  target_compile_definitions(dssdem_study PRIVATE DSSDEM_HAVE_MPI=1)
endif()

add_library(dssdem_cli
  cli/progress.cpp
  cli/interrupt.cpp
  cli/scene_command.cpp
  cli/bench_command.cpp
  cli/bench_workload.cpp
  cli/report_command.cpp
  cli/run_driver.cpp
  cli/run_command.cpp
  cli/sweep_command.cpp
  cli/calibrate_command.cpp
  cli/lab_from_run_command.cpp
)
target_link_libraries(dssdem_cli PUBLIC dssdem_results CLI11::CLI11 PRIVATE dssdem_warnings)
target_link_libraries(dssdem_cli PUBLIC dssdem_report dssdem_study)
target_link_libraries(dssdem_cli PRIVATE dssdem_version)

add_executable(dssdem cli/main.cpp)
add_dependencies(dssdem dssdem_build_info)
target_link_libraries(dssdem PRIVATE dssdem_version)
target_link_libraries(dssdem PRIVATE dssdem_cli dssdem_warnings)
