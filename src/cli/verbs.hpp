// The verbs beyond `scene`: their options and dispatch, kept apart from main().
#pragma once

#include <CLI/CLI.hpp>

namespace cli {

struct Verbs {};

void register_verbs(CLI::App& app, Verbs& verbs, int& threads);
int dispatch_verbs(CLI::App& app, const Verbs& verbs);

}  // namespace cli
