#ifndef ALTPILOT_CLIENTS_EVAL_TICK_BENCH_H_
#define ALTPILOT_CLIENTS_EVAL_TICK_BENCH_H_

#include <cstdint>
#include <string>

#include "absl/status/statusor.h"
#include "nlohmann/json.hpp"

// `altpilot bench tick`: the closed-loop tick's stages — vehicle (the simulator's step: LiDAR scan
// and camera frame), perception, localization (a known start, tracking), planner (the route's
// tracking tick) — timed over the same drive twice, side by side: once through the services'
// request functions in this process (eval's path) and once through every service over loopback
// gRPC (the car's path). The car is driven on the truth along a seeded route (eval's route
// follower), so both runs see the same frames whatever the estimate does.
namespace altpilot::eval {

struct TickBenchOptions {
  std::string map_path;  // required
  int ticks = 300;       // [10, 100000]
  uint64_t seed = 1;     // the route and the simulator
  int particles = 2000;  // while tracking
  double dt_s = 0.1;
};

// {"in_process": {stage: {p50, p90, p99, max}}, "grpc": {…}, "bytes_per_tick": {stage: request +
// response bytes, median over the ticks, and "total"}, "sim_to_wall_in_process", "sim_to_wall_grpc",
// "ticks", "map", "particles"}; stages vehicle, perception, localization, planner, tick (ms).
// INVALID_ARGUMENT for bad options or a map without a route for the bench.
absl::StatusOr<nlohmann::json> RunTickBench(const TickBenchOptions& options);

}  // namespace altpilot::eval

#endif  // ALTPILOT_CLIENTS_EVAL_TICK_BENCH_H_
