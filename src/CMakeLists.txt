# The layers as libraries: dem (the engine) <- dss (the lab test) <- results (its files) <- report,
# study <- cli (the program); io (generic formats) serves dem's users and results.
add_library(dssdem_dem
  dem/particles.cpp
  dem/material.cpp
  dem/walls.cpp
  dem/neighbor_list.cpp
  dem/near_pairs.cpp
  dem/simulation.cpp
  dem/forces.cpp
  dem/pair_kernel.cpp
  dem/wall_kernel.cpp
  dem/ball_moves.cpp
  dem/thread_balance.cpp
  dem/integrator.cpp
  dem/time_step.cpp
  dem/diagnostics.cpp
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
  dss/specimen.cpp
  dss/measurement_sphere.cpp
  dss/apparatus.cpp
  dss/cyclic.cpp
  dss/cycle_table.cpp
  dss/sample.cpp
  dss/summary.cpp
  dss/dss_run.cpp
)
target_link_libraries(dssdem_dss PUBLIC dssdem_dem fmt::fmt PRIVATE dssdem_warnings)

# io/: generic file formats (TOML reader, ball CSV, binary encoding, VTK XML, results folders,
# engine scenes); they know the engine, not the DSS test.
add_library(dssdem_io
  io/toml_reader.cpp
  io/ball_csv.cpp
  io/ball_csv_writer.cpp
  io/scene_config.cpp
  io/output_dir.cpp
  io/vtk_writer.cpp
  io/binary_io.cpp
)
target_link_libraries(dssdem_io PUBLIC dssdem_dem PkgConfig::TOMLPP fmt::fmt PRIVATE dssdem_warnings)

# results/: the DSS test's files (case files, history, summary, log, checkpoints, force chains,
# lab data), written and read with io's formats.
add_library(dssdem_results
  results/force_chains.cpp
  results/lab_data.cpp
  results/case_config.cpp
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
  report/figures.cpp
  report/html.cpp
  report/report.cpp
)
target_link_libraries(dssdem_report PUBLIC dssdem_results PRIVATE dssdem_warnings)
target_compile_definitions(dssdem_report PRIVATE DSSDEM_VERSION="${PROJECT_VERSION}")

# study/: studies of many runs (calibration against lab tests; the run pool of sweep and
# calibrate, local or over MPI ranks).
add_library(dssdem_study
  study/child_runs.cpp
  study/mpi_session.cpp
  study/run_pool.cpp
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
  cli/run_command.cpp
  cli/sweep_command.cpp
  cli/calibrate_command.cpp
  cli/lab_from_run_command.cpp
)
target_link_libraries(dssdem_cli PUBLIC dssdem_results CLI11::CLI11 PRIVATE dssdem_warnings)
target_link_libraries(dssdem_cli PUBLIC dssdem_report dssdem_study)
target_compile_definitions(dssdem_cli PRIVATE DSSDEM_VERSION_STRING="${PROJECT_VERSION}")

add_executable(dssdem cli/main.cpp)
target_compile_definitions(dssdem PRIVATE DSSDEM_VERSION="${PROJECT_VERSION}")
target_link_libraries(dssdem PRIVATE dssdem_cli dssdem_warnings)
