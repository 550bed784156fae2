#include <malloc.h>

#include <cstdlib>
#include <cstring>

#include <CLI/CLI.hpp>

#include "clients/cli/commands.h"
#include "common/logging.h"

namespace {

// Every service allocates and frees the tick's buffers each 100 ms on its RPC threads (a frame's
// scan and feature image, the ESDF, matching's patch matrix: 0.1-2 MB each). By default glibc maps
// blocks that large afresh and hands a freed arena top back to the kernel, so each tick paid page
// faults for them again: perception over loopback gRPC took 9.4 ms p50 against 4.6 ms in process
// for the same request (docs/benchmarks.md). Blocks up to 32 MB now come from the arenas, and an
// arena keeps up to 64 MB of free top; a GLIBC_TUNABLES malloc setting given by the user wins.
void TuneMalloc() {
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  if (tunables != nullptr && std::strstr(tunables, "glibc.malloc.") != nullptr) return;
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 64 << 20);
}

}  // namespace

int main(int argc, char** argv) {
  TuneMalloc();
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
