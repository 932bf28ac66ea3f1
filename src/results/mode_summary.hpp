// summary.json keys of the shear modes beyond the drained monotonic test: the lateral boundary,
// the constant-volume pore-pressure record and the cyclic test's liquefaction and cycle table.
// Keys are only added, never renamed (README.md, Outputs); docs/MODES.md lists them.
#pragma once

#include <nlohmann/json.hpp>

#include "dss/dss_run.hpp"

namespace results {

void add_mode_keys(const dss::DssRun& run, nlohmann::json& summary);

}  // namespace results
