# Unit tests: one file per topic (STYLE.md), explicit sources.
dssdem_test(unit_toml_reader toml_reader_test.cpp)
dssdem_test(unit_ball_csv ball_csv_test.cpp)
dssdem_test(unit_scene_config scene_config_test.cpp)
dssdem_test(unit_walls walls_test.cpp)
dssdem_test(unit_material material_test.cpp)
dssdem_test(unit_particles particles_test.cpp)
dssdem_test(unit_neighbor_history neighbor_history_test.cpp)
dssdem_test(unit_scene_command scene_command_test.cpp)
