#ifndef ALTPILOT_SERVICES_PILOT_SERVER_PILOT_H_
#define ALTPILOT_SERVICES_PILOT_SERVER_PILOT_H_

#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <thread>

#include "absl/status/statusor.h"
#include "absl/synchronization/mutex.h"
#include "altpilot/v1/localization.grpc.pb.h"
#include "altpilot/v1/perception.grpc.pb.h"
#include "altpilot/v1/pilot.pb.h"
#include "altpilot/v1/planner.grpc.pb.h"
#include "altpilot/v1/sim.grpc.pb.h"
#include "services/map/client/evidence_spool.h"
#include "services/pilot/mission_machine.h"

namespace altpilot::pilot::server {

// Where the pilot's services are, and how long each may take per tick.
struct PilotConfig {
  std::string sim = "127.0.0.1:50056";  // the vehicle (the simulator's lockstep Step)
  std::string perception = "127.0.0.1:50052";
  std::string localization = "127.0.0.1:50053";
  std::string planner = "127.0.0.1:50054";
  std::chrono::milliseconds vehicle_deadline{10000};
  std::chrono::milliseconds stage_deadline{2000};  // perception, localization, planner per call
  std::chrono::milliseconds initialize_deadline{30000};
  // Consecutive ticks without a frame from the vehicle before the mission fails.
  int max_vehicle_failures = 50;
  // Every mission's defaults (MissionOptions overrides some of them per mission).
  MissionConfig mission;
  // The landmark audit (docs/landmark_audit.md): with a spool, every mission's localization
  // session gathers evidence, and each batch goes to the spool under this vehicle's id.
  std::string vehicle_id = "car-1";
};

// The per-vehicle executive: one mission at a time, run by a tick loop on its own thread:
// vehicle Step(command) → frame → perception Process → localization Update → mission state
// machine → planner (route once, then Plan each tick) or the creep controller → the next command.
// Every call has a deadline; a call that fails puts the car in a controlled stop with the reason,
// and the loop keeps ticking (so it resumes when the service is back). Thread-safe.
// What one tick saw and decided, for a recorder (`altpilot drive --record`): the messages as they
// crossed the wire. `initialize` is set on the tick after the session was (re)opened; `perception`
// is null when perception did not answer. Valid during the observer's call only.
struct TickRecord {
  const v1::InitializeRequest* initialize = nullptr;
  const v1::SensorFrame* frame = nullptr;
  const v1::PerceptionResult* perception = nullptr;
  const v1::UpdateRequest* update = nullptr;
  const v1::PoseEstimate* estimate = nullptr;
  const v1::MissionStatus* status = nullptr;
};

class Pilot {
 public:
  using Listener = std::function<void(const v1::MissionStatus&)>;
  using TickObserver = std::function<void(const TickRecord&)>;

  // `evidence`: the audit's outbox to the map service (null: no audit).
  explicit Pilot(PilotConfig config, std::shared_ptr<map::client::EvidenceSpool> evidence = nullptr);
  ~Pilot();  // cancels a running mission and joins its thread

  // FAILED_PRECONDITION while a mission runs; INVALID_ARGUMENT for a goal or options that cannot
  // work. Returns the first status (LOCALIZING) at once; the loop runs on.
  absl::StatusOr<v1::MissionStatus> Start(const v1::StartMissionRequest& request);
  absl::StatusOr<v1::MissionStatus> Cancel(const std::string& mission_id);
  absl::StatusOr<v1::MissionStatus> Get(const std::string& mission_id);
  // Blocks until the current mission has ended (or `timeout`); its final status.
  absl::StatusOr<v1::MissionStatus> Wait(std::chrono::milliseconds timeout);

  int Subscribe(Listener listener);
  void Unsubscribe(int token);
  // Called on the mission thread at the end of every tick that got a frame (null: none). Set it
  // before Start; the tick waits for it.
  void SetTickObserver(TickObserver observer);

 private:
  struct Clients;  // the gRPC clients of the services the loop drives
  void Run(v1::StartMissionRequest request, std::string mission_id);
  void Publish(const v1::MissionStatus& status);

  const PilotConfig config_;
  const std::shared_ptr<map::client::EvidenceSpool> evidence_;
  std::unique_ptr<Clients> clients_;
  absl::Mutex start_mu_;  // serializes Start (it joins the previous mission's thread)
  absl::Mutex mu_;
  v1::MissionStatus current_ ABSL_GUARDED_BY(mu_);
  std::map<std::string, v1::MissionStatus> finished_ ABSL_GUARDED_BY(mu_);
  bool running_ ABSL_GUARDED_BY(mu_) = false;
  bool cancel_ ABSL_GUARDED_BY(mu_) = false;
  bool shutdown_ ABSL_GUARDED_BY(mu_) = false;
  uint64_t next_mission_ ABSL_GUARDED_BY(mu_) = 1;
  // Mission ids are "mission-<this pilot's run>-<n>": unique across restarts of the pilot, so the
  // gateway's goal store never mixes up two pilots' "mission-1".
  const std::string run_id_;
  std::map<int, Listener> listeners_ ABSL_GUARDED_BY(mu_);
  TickObserver tick_observer_ ABSL_GUARDED_BY(mu_);
  int next_token_ ABSL_GUARDED_BY(mu_) = 1;
  std::thread thread_;
};

}  // namespace altpilot::pilot::server

#endif  // ALTPILOT_SERVICES_PILOT_SERVER_PILOT_H_
