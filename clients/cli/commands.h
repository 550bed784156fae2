#ifndef ALTPILOT_CLIENTS_CLI_COMMANDS_H_
#define ALTPILOT_CLIENTS_CLI_COMMANDS_H_

#include <string>

#include <CLI/CLI.hpp>

#include "absl/status/status.h"

// The `altpilot` command line: one binary, one Register* function per command group.
namespace altpilot::cli {

void RegisterMapCommands(CLI::App& app);
void RegisterLandmarkCommands(CLI::App& app);
void RegisterServeCommands(CLI::App& app);
void RegisterTownCommand(CLI::App& app);
void RegisterDemoCommand(CLI::App& app);
void RegisterSimCommands(CLI::App& app);
void RegisterPerceptionCommands(CLI::App& app);
void RegisterBenchCommands(CLI::App& app);
// `bench goals` (goal_bench.cc), added under `bench`.
void AddGoalsBench(CLI::App& bench);
void RegisterUpCommand(CLI::App& app);
void RegisterDriveCommand(CLI::App& app);
void RegisterEvalCommand(CLI::App& app);
void RegisterReplayCommand(CLI::App& app);
void RegisterGoalCommand(CLI::App& app);
void RegisterHealthCommand(CLI::App& app);

// Ends the command with `status`: prints "error: <message>" to stderr and exits 1 (2 for
// INVALID_ARGUMENT, i.e. a usage problem) unless OK.
void Exit(const absl::Status& status);

}  // namespace altpilot::cli

#endif  // ALTPILOT_CLIENTS_CLI_COMMANDS_H_
