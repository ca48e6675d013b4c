// Sub-commands of the headless `caldem` program. Each returns the exit code.
#pragma once

#include <string>
#include <vector>

namespace caldem::app {

using Args = std::vector<std::string>;

int command_run(const Args& args);
int command_check(const Args& args);
int command_bench(const Args& args);
int command_render(const Args& args);
int command_batch(const Args& args);
int command_generate(const Args& args);
int command_analyze(const Args& args);
int command_sweep(const Args& args);
int command_calibrate(const Args& args);
int command_validate(const Args& args);

// True when args holds -h or --help.
bool wants_help(const Args& args);

// SCENARIO [--out DIR] [--threads N], the arguments of run and generate.
struct ScenarioArgs {
  std::string file, out;
  int threads = 0;
};
// Returns 0 when they parse, else prints why (naming `command`) and returns
// the exit code 2. `more` is said when a second scenario is given.
int parse_scenario_args(const Args& args, const char* command, const char* more, ScenarioArgs& parsed);

// "a,b,,c" -> {"a", "b", "c"}: the comma lists of the options.

}  // namespace caldem::app
