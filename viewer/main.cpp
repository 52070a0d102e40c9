// softao — the command: dispatches to a subcommand (render, compare, sweep, bake, view).
#include <array>
#include <cstdio>
#include <exception>
#include <iostream>
#include <string>

#include "commands.hpp"

#ifndef SOFTAO_VERSION
#define SOFTAO_VERSION "0.0.0"
#endif

namespace softao::cli {
namespace {

// The command table. To add a subcommand: write viewer/cmd_<name>.cpp defining run_<name>
// (declared in commands.hpp), add it to viewer/CMakeLists.txt, and put run_<name> in its line
// here in place of nullptr. A null entry reports `unavailable` and exits 2.
struct Command {
  std::string_view name;
  std::string_view summary;
  CommandMain run;
  std::string_view unavailable;  // why run is null in this build
};

constexpr std::array kCommands = {
    Command{"render", "render a scene to images and timing stats", run_render, ""},
    Command{"compare", "compare AO images against a reference (error metrics)", run_compare, ""},
    Command{"sweep", "render a parameter sweep and report quality against a reference", run_sweep,
            ""},
    Command{"bake", "bake the ray-traced reference AO for a scene", run_bake, ""},
#ifdef SOFTAO_HAVE_SDL2
    Command{"view", "interactive viewer window", run_view, ""},
#else
    Command{"view", "interactive viewer window", nullptr,
            "this build has no SDL2; install libsdl2-dev and rebuild"},
#endif
};

void print_help() {
  std::cout << "softao " SOFTAO_VERSION
               " - CPU tile rasterizer with screen-space and ray-traced ambient occlusion\n\n"
               "usage: softao COMMAND [options]\n"
               "       softao --help | --version\n\n"
               "commands:\n";
  for (const Command& command : kCommands) {
    std::string name(command.name);
    name.resize(10, ' ');
    std::cout << "  " << name << command.summary;
    if (command.run == nullptr) std::cout << " (not available in this build)";
    std::cout << "\n";
  }
  std::cout << "\n'softao COMMAND --help' describes a command's options; 'softao render --help'"
               " lists every render flag with its default.\n";
}

}  // namespace

int report_error(int exit_code, std::string_view message) {
  std::string line(message);
  for (char& c : line) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  std::fprintf(stderr, "softao: %s\n", line.c_str());
  return exit_code;
}

}  // namespace softao::cli

int main(int argc, char** argv) {
  using namespace softao::cli;
  if (argc < 2) return report_error(kExitUsage, "no command given (try 'softao --help')");
  const std::string_view first = argv[1];
  if (first == "--help" || first == "-h" || first == "help") {
    print_help();
    return kExitOk;
  }
  if (first == "--version") {
    std::cout << "softao " SOFTAO_VERSION "\n";
    return kExitOk;
  }
  for (const Command& command : kCommands) {
    if (command.name != first) continue;
    if (command.run == nullptr) {
      return report_error(kExitUsage, "'" + std::string(first) +
                                          "' is not available in this build (" +
                                          std::string(command.unavailable) + ")");
    }
    const Args args(argv + 2, argv + argc);
    try {
      return command.run(args);
    } catch (const std::exception& error) {
      return report_error(kExitFailure, std::string("internal error: ") + error.what());
    } catch (...) {
      return report_error(kExitFailure, "internal error");
    }
  }
  if (first.starts_with("-")) {
    return report_error(kExitUsage, "unknown option '" + std::string(first) +
                                        "' (a command comes first; try 'softao --help')");
  }
  return report_error(kExitUsage,
                      "unknown command '" + std::string(first) + "' (try 'softao --help')");
}
