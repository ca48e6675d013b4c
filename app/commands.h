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

// True when args holds -h or --help.
bool wants_help(const Args& args);

// "a,b,,c" -> {"a", "b", "c"}: the comma lists of the options.
std::vector<std::string> split(const std::string& text, char sep);

}  // namespace caldem::app
