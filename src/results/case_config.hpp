// DSS case files (`dssdem run` / `check`): TOML <-> dss::CaseSpec. Keys carry their unit in
// their name; every key but `id` has a default. The keys are listed once, in
// results/case_table.cpp, from which the reader, the writer and docs/CASE-FILES.md's key table
// are produced; the checks that span keys (check_case_physics) are here.
#pragma once

#include <string>
#include <vector>

#include "dss/case_spec.hpp"

namespace results {

// Reads and checks a case (throws io::InputError naming file, line, key, found and expected),
// including the physical checks: the balls fit, the measurement sphere fits, each stage's fixed
// time step is below the stage's refusal limit (dss::stage_time_steps). `check_time_steps` false
// leaves that one check out: for measuring the stability limits themselves (`run
// --unchecked-time-step`), nothing else.
dss::CaseSpec read_case(const std::string& path, bool check_time_steps = true);
// The same for a case's text already read (`name` stands for the file in messages).
dss::CaseSpec read_case_text(const std::string& text, const std::string& name);

// Re-checks the physical constraints after overrides such as --scale or --gamma-max.
void check_case_physics(const dss::CaseSpec& spec, const std::string& path,
                        bool check_time_steps = true);

// What a valid case may still get wrong, as lines for the log: each stage whose time step is
// above the assembly bound (refused only above the refusal limit).
std::vector<std::string> time_step_warnings(const dss::CaseSpec& spec);

// The fully resolved case as TOML (every key, with its value in the file's units). A given
// specimen's balls_file is written as held (the path from the working folder: a results folder's
// case.toml names its own copy, start_run_folder).
std::string case_to_toml(const dss::CaseSpec& spec);

}  // namespace results
