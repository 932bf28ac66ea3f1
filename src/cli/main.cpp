// dssdem: the command line. Each verb parses its options here and hands over to its own file.
// Exit codes (DESIGN.md): 0 ok, 2 bad input, 3 the simulation failed, 130 interrupted.
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <omp.h>

#include "cli/scene_command.hpp"
#include "cli/verbs.hpp"
#include "io/input_error.hpp"

namespace {
void set_threads(int threads) {
  if (threads > 0) omp_set_num_threads(threads);
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"dssdem: discrete element simulation of the direct simple shear test"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string(DSSDEM_VERSION));

  int threads = 0;
  cli::SceneOptions scene;
  auto* scene_cmd = app.add_subcommand("scene", "Run a generic engine scene (balls from CSV, walls)");
  scene_cmd->add_option("SCENE", scene.scene_file, "Scene file (TOML)")->required();
  scene_cmd->add_option("--out", scene.out_dir, "Results folder")->required();
  scene_cmd->add_option("--threads", threads, "OpenMP threads (default: all cores)")->check(CLI::PositiveNumber);
  scene_cmd->add_flag("--force", scene.force, "Write over an existing results folder");

  cli::Verbs verbs;
  cli::register_verbs(app, verbs, threads);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  set_threads(threads);
  try {
    if (scene_cmd->parsed()) return cli::run_scene(scene);
    return cli::dispatch_verbs(app, verbs);
  } catch (const io::InputError& e) {
    fmt::print(stderr, "dssdem: error: {}\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "dssdem: the simulation failed: {}\n", e.what());
    return 3;
  }
}
