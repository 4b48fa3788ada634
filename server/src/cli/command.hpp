#pragma once
// CLI subcommands. Each lives in its own file in this folder and registers itself with
//   MPB_COMMAND(map, "maps: gen, import, ecs, info, export, problems") { ... return exit code; }
// These files are compiled straight into the executable (not a static library), so the
// registrations are never dropped by the linker.
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "cli/args.hpp"

namespace mpb::cli {

using CommandFn = std::function<int(Args&)>;

struct Command {
  std::string summary;
  CommandFn run;
};

std::map<std::string, Command>& commands();

struct CommandRegistrar {
  CommandRegistrar(const char* name, const char* summary, CommandFn fn) {
    commands()[name] = Command{summary, std::move(fn)};
  }
};

}  // namespace mpb::cli

#define MPB_COMMAND(name, summary)                                                               \
  static int mpb_command_##name(::mpb::cli::Args& args);                                         \
  static ::mpb::cli::CommandRegistrar mpb_registrar_##name(#name, summary, &mpb_command_##name); \
  static int mpb_command_##name(::mpb::cli::Args& args)
