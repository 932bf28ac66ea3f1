# The layers as libraries: dem (engine) <- dss (the lab test); io serves both; cli is the program.
add_library(dssdem_dem
  dem/particles.cpp
  dem/material.cpp
  dem/walls.cpp
  dem/neighbor_list.cpp
  dem/simulation.cpp
  dem/forces.cpp
  dem/integrator.cpp
  dem/time_step.cpp
  dem/diagnostics.cpp
)
target_include_directories(dssdem_dem PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dssdem_dem PUBLIC OpenMP::OpenMP_CXX PRIVATE dssdem_warnings)

add_library(dssdem_io
  io/toml_reader.cpp
  io/ball_csv.cpp
  io/scene_config.cpp
  io/output_dir.cpp
)
target_link_libraries(dssdem_io PUBLIC dssdem_dem PkgConfig::TOMLPP fmt::fmt nlohmann_json::nlohmann_json
  PRIVATE dssdem_warnings)

add_library(dssdem_cli
  cli/progress.cpp
  cli/scene_command.cpp
)
target_link_libraries(dssdem_cli PUBLIC dssdem_io CLI11::CLI11 PRIVATE dssdem_warnings)

add_executable(dssdem cli/main.cpp)
target_compile_definitions(dssdem PRIVATE DSSDEM_VERSION="${PROJECT_VERSION}")
target_link_libraries(dssdem PRIVATE dssdem_cli dssdem_warnings)
