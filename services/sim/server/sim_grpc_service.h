#ifndef ALTPILOT_SERVICES_SIM_SERVER_SIM_GRPC_SERVICE_H_
#define ALTPILOT_SERVICES_SIM_SERVER_SIM_GRPC_SERVICE_H_

#include <memory>

#include "absl/base/thread_annotations.h"
#include "absl/synchronization/mutex.h"
#include "altpilot/v1/sim.grpc.pb.h"
#include "common/rpc/bounded_executor.h"
#include "services/sim/simulator.h"

namespace altpilot::sim::server {

// Reset as the service runs it, without the transport: the scenario from the request, the
// simulator, and (when given_map_dir is set) the given map written there. In-process callers
// (evaluation) use it so they run exactly the service's simulation.
absl::StatusOr<std::unique_ptr<Simulator>> ResetFromRequest(const v1::ResetRequest& request, v1::ResetResponse* response);

// Step as the service runs it (dt 0 = the default 0.1 s).
absl::Status StepFromRequest(Simulator& sim, const v1::StepRequest& request, v1::SensorFrame* frame);

// The thin gRPC adapter of the simulator (callback API). One simulated vehicle per service;
// Reset, Step and GetTruth run on a one-thread worker (the simulation is lockstep, so calls are
// serialized and none blocks a callback thread); a full queue answers RESOURCE_EXHAUSTED.
class SimGrpcService final : public v1::SimService::CallbackService {
 public:
  SimGrpcService();
  ~SimGrpcService() override;

  grpc::ServerUnaryReactor* Reset(grpc::CallbackServerContext*, const v1::ResetRequest*, v1::ResetResponse*) override;
  grpc::ServerUnaryReactor* Step(grpc::CallbackServerContext*, const v1::StepRequest*, v1::SensorFrame*) override;
  grpc::ServerUnaryReactor* GetTruth(grpc::CallbackServerContext*, const v1::GetTruthRequest*, v1::Truth*) override;

 private:
  grpc::ServerUnaryReactor* Offload(grpc::CallbackServerContext* ctx, std::function<absl::Status()> work);

  absl::Mutex mu_;
  std::unique_ptr<Simulator> sim_ ABSL_GUARDED_BY(mu_);
  // Last in the declaration order: destroyed (drained) first, while sim_ is still alive.
  std::unique_ptr<rpc::BoundedExecutor> executor_;
};

}  // namespace altpilot::sim::server

#endif  // ALTPILOT_SERVICES_SIM_SERVER_SIM_GRPC_SERVICE_H_
