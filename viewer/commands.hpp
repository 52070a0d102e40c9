// softao CLI — the subcommands and the conventions they share (exit codes, error lines).
#pragma once
#include <string>
#include <string_view>
#include <vector>

namespace softao::cli {

// Exit status: 0 success, 2 bad usage or input (flag, value, file), 1 internal failure.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitUsage = 2;

using Args = std::vector<std::string>;  // the arguments after the subcommand name
using CommandMain = int (*)(const Args& args);

// Prints exactly one line "softao: <message>" on stderr (newlines in `message` are flattened)
// and returns `exit_code`.
int report_error(int exit_code, std::string_view message);

// Each subcommand lives in viewer/cmd_<name>.cpp and is listed in main.cpp's command table.
int run_render(const Args& args);
int run_compare(const Args& args);  // viewer/cmd_compare.cpp (when it exists)
int run_sweep(const Args& args);    // viewer/cmd_sweep.cpp
int run_bake(const Args& args);     // viewer/cmd_bake.cpp
int run_view(const Args& args);     // viewer/view_*.cpp (needs SDL2)

}  // namespace softao::cli
