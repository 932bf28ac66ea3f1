#include "cli/verbs.hpp"

namespace cli {

void register_verbs(CLI::App&, Verbs&, int&) {}

int dispatch_verbs(CLI::App&, const Verbs&) { return 2; }

}  // namespace cli
