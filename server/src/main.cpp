// mpbench: design and evaluate two-stage quadrotor motion planners. `mpbench help` lists the
// subcommands; each lives in src/cli/<name>.cpp.
#include <cstdio>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "cli/command.hpp"

namespace mpb::cli {

std::map<std::string, Command>& commands() {
  static std::map<std::string, Command> table;
  return table;
}

}  // namespace mpb::cli

namespace {

void print_help() {
  std::cout << "mpbench — design and evaluate two-stage quadrotor motion planners\n\n"
               "usage: mpbench <command> [arguments]\n\ncommands:\n";
  for (const auto& [name, command] : mpb::cli::commands())
    std::printf("  %-10s %s\n", name.c_str(), command.summary.c_str());
  std::cout << "\nSee README.md and docs/cli.md for every option.\n";
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> tokens(argv + 1, argv + argc);
  if (tokens.empty() || tokens[0] == "help" || tokens[0] == "--help" || tokens[0] == "-h") {
    print_help();
    return tokens.empty() ? 2 : 0;
  }
  const std::string name = tokens[0];
  auto& table = mpb::cli::commands();
  auto it = table.find(name);
  if (it == table.end()) {
    std::cerr << "mpbench: unknown command '" << name << "' (try `mpbench help`)\n";
    return 2;
  }
  tokens.erase(tokens.begin());
  mpb::cli::Args args(std::move(tokens));
  try {
    return it->second.run(args);
  } catch (const mpb::cli::UsageError& e) {
    std::cerr << "mpbench " << name << ": " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "mpbench " << name << ": error: " << e.what() << "\n";
    return 1;
  }
}
