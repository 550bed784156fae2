#include <CLI/CLI.hpp>

#include "clients/cli/commands.h"
#include "common/logging.h"

int main(int argc, char** argv) {
  CLI::App app{"altpilot: drive to any point of an OpenStreetMap road network with language landmarks"};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "Show help for every command");
  std::string log_level;
  app.add_option("--log-level", log_level, "debug, info, warning or error (default info; or ALTPILOT_LOG_LEVEL)")
      ->check(CLI::IsMember({"debug", "info", "warning", "warn", "error"}))
      ->each([](const std::string& v) {
        altpilot::LogLevel level;
        if (altpilot::ParseLogLevel(v, &level)) altpilot::SetLogLevel(level);
      });
  altpilot::cli::RegisterMapCommands(app);
  altpilot::cli::RegisterLandmarkCommands(app);
  altpilot::cli::RegisterServeCommands(app);
  altpilot::cli::RegisterTownCommand(app);
  altpilot::cli::RegisterSimCommands(app);
  altpilot::cli::RegisterPerceptionCommands(app);
  altpilot::cli::RegisterBenchCommands(app);
  altpilot::cli::RegisterDemoCommand(app);
  altpilot::cli::RegisterDriveCommand(app);
  altpilot::cli::RegisterEvalCommand(app);
  altpilot::cli::RegisterReplayCommand(app);
  altpilot::cli::RegisterGoalCommand(app);
  altpilot::cli::RegisterUpCommand(app);
  altpilot::cli::RegisterHealthCommand(app);
  CLI11_PARSE(app, argc, argv);
  return 0;
}
