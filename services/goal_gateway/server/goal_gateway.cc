#include "services/goal_gateway/server/goal_gateway.h"

#include <algorithm>

#include <google/protobuf/util/time_util.h>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/time/clock.h"
#include "common/logging.h"
#include "common/rpc/client.h"
#include "common/rpc/status.h"
#include "services/goal_gateway/server/serialization.h"

namespace altpilot::goal_gateway::server {
namespace {

constexpr uint32_t kMaxSearchK = 100;
constexpr uint32_t kMaxListLimit = 10000;
// Past missions listed in a vehicle's history.
constexpr int kListedMissions = 50;

// An ended mission's history into the goal store, so that it outlives the gateway's memory.
void KeepEnded(GoalStore* goals, const std::string& vehicle, const VehicleHistoryStore::Ended& ended) {
  const StoredMission row{vehicle, ended.summary.mission_id(), absl::ToUnixMillis(absl::Now()),
                          ended.summary.SerializeAsString(), ended.history.SerializeAsString()};
  if (auto s = goals->PutMission(row); !s.ok()) {
    ALTPILOT_LOG(WARNING) << "the history of mission " << row.mission_id << " of " << vehicle
                          << " was not kept: " << s;
  }
}

int64_t MillisOf(const google::protobuf::Timestamp& t) {
  return google::protobuf::util::TimeUtil::TimestampToMilliseconds(t);
}

// The vehicle's missions newest first: those in memory (current), then those the goal store kept
// when they ended, then those its goals started (listed only); the goals give each its goal id,
// description and submission time.
absl::StatusOr<std::vector<v1::MissionSummary>> MissionList(const VehicleHistoryStore& memory, const GoalStore& store,
                                                            const std::string& vehicle) {
  std::vector<v1::MissionSummary> out = memory.Summaries(vehicle);
  const auto find = [&](const std::string& id) -> v1::MissionSummary* {
    for (auto& m : out) {
      if (m.mission_id() == id) return &m;
    }
    return nullptr;
  };
  auto kept = store.MissionsOf(vehicle, kListedMissions);
  if (!kept.ok()) return kept.status();
  for (const StoredMission& k : *kept) {
    v1::MissionSummary s;
    if (find(k.mission_id) != nullptr || !s.ParseFromString(k.summary)) continue;
    s.set_kept(true);
    out.push_back(std::move(s));
  }
  auto goals = store.GoalsOf(vehicle, kListedMissions);
  if (!goals.ok()) return goals.status();
  for (const StoredGoal& g : *goals) {
    v1::GoalRecord record;
    if (!record.ParseFromString(g.payload)) continue;
    v1::MissionSummary* s = find(g.mission_id);
    if (s == nullptr) {
      s = &out.emplace_back();
      s->set_mission_id(g.mission_id);
      s->set_state(record.mission().state());
    }
    s->set_goal_id(record.id());
    s->set_description(record.resolution().description());
    *s->mutable_started() = record.created();
  }
  std::stable_sort(out.begin(), out.end(), [](const v1::MissionSummary& a, const v1::MissionSummary& b) {
    return MillisOf(a.started()) > MillisOf(b.started());
  });
  if (out.size() > kListedMissions) out.resize(kListedMissions);
  return out;
}

template <typename Response, typename Call>
absl::StatusOr<Response> CallMap(Call call, std::chrono::milliseconds deadline, const std::string& address) {
  Response resp;
  auto ctx = rpc::MakeClientContext(deadline);
  if (auto s = rpc::FromGrpcStatus(call(ctx.get(), &resp), "map service " + address); !s.ok()) return s;
  return resp;
}

}  // namespace

absl::StatusOr<std::unique_ptr<GoalGateway>> GoalGateway::Create(const GatewayOptions& options) {
  std::unique_ptr<GoalGateway> g(new GoalGateway());
  g->options_ = options;
  g->mission_options_ = options.mission;
  if (options.vehicles.empty()) return absl::InvalidArgumentError("goal_gateway.vehicles is empty: give at least one");
  if (!options.vehicles.count(options.default_vehicle)) {
    return absl::InvalidArgumentError(
        absl::StrCat("goal_gateway.default_vehicle '", options.default_vehicle, "' is not among the vehicles"));
  }
  if (options.tokens_file.empty()) {
    g->auth_ = auth::TokenAuthenticator::Ephemeral(options.auth, &g->run_rider_token_, &g->run_operator_token_);
  } else {
    auto a = auth::TokenAuthenticator::FromFile(options.tokens_file, options.auth);
    if (!a.ok()) return a.status();
    g->auth_ = std::move(*a);
  }
  auto store = GoalStore::Open(options.store_path);
  if (!store.ok()) return store.status();
  g->store_ = std::move(*store);
  auto parser = GoalTextParser::Create(options.offline, options.llm);
  if (!parser.ok()) return parser.status();
  g->parser_ = std::move(*parser);
  g->world_ = std::make_unique<MapServiceGoalWorld>(options.map_service, options.deadline);
  auto resolver = GoalResolver::Create(g->world_.get(), g->parser_.get(), options.resolver);
  if (!resolver.ok()) return resolver.status();
  g->resolver_ = std::move(*resolver);
  g->map_rpc_ = v1::MapService::NewStub(rpc::MakeChannel(options.map_service));  // generated gRPC client
  for (const auto& [id, address] : options.vehicles) {
    g->pilots_[id] = v1::PilotService::NewStub(rpc::MakeChannel(address));  // generated gRPC client
  }
  for (const auto& [id, stub] : g->pilots_) {
    VehicleHistoryStore* history = g->history_.get();
    GoalStore* goals = g->store_.get();
    const std::string vehicle = id;
    g->history_watches_.push_back(std::make_unique<VehicleWatch>(
        stub.get(),
        [history, goals, vehicle](const v1::MissionStatus& s) {
          if (auto ended = history->Add(vehicle, s)) KeepEnded(goals, vehicle, *ended);
        },
        1));
  }
  return g;
}

void GoalGateway::SetMissionOptions(const v1::MissionOptions& options) {
  absl::MutexLock lock(&mission_mu_);
  mission_options_ = options;
}

absl::StatusOr<v1::PilotService::Stub*> GoalGateway::PilotOf(const std::string& vehicle_id) {
  const std::string id = vehicle_id.empty() ? options_.default_vehicle : vehicle_id;
  auto it = pilots_.find(id);
  if (it == pilots_.end()) {
    std::vector<std::string> known;
    for (const auto& [k, v] : pilots_) known.push_back(k);
    return absl::NotFoundError(absl::StrCat("unknown vehicle '", id, "' (known: ", absl::StrJoin(known, ", "), ")"));
  }
  return it->second.get();
}

std::optional<geo::LatLon> GoalGateway::CarPosition(const std::string& vehicle_id) {
  auto pilot = PilotOf(vehicle_id);
  if (!pilot.ok()) return std::nullopt;
  v1::GetMissionRequest get;
  v1::MissionStatus status;
  auto ctx = rpc::MakeClientContext(options_.deadline);
  if (!(*pilot)->GetMission(ctx.get(), get, &status).ok()) return std::nullopt;
  if (status.estimate().health() != v1::LOCALIZED) return std::nullopt;
  auto m = world_->Map();  // the frame the car's estimate is in
  if (!m.ok()) return std::nullopt;
  const auto& p = status.estimate().pose().pose();
  return (*m)->projection().ToLatLon(Eigen::Vector2d(p.x(), p.y()));
}

absl::StatusOr<v1::GoalResolution> GoalGateway::ResolveAuthorized(const v1::GoalRequest& request) {
  auto q = FromProto(request);
  if (!q.ok()) return q.status();
  // Near-ties are decided from where the rider says they are, else from where the car knows it is.
  const bool from_car = !q->from && !q->text.empty();
  if (from_car) q->from = CarPosition(request.vehicle_id());
  auto r = resolver_->Resolve(*q);
  if (!r.ok()) return r.status();
  if (from_car && q->from && !r->note.empty() && !r->ambiguous) r->note += ", from the car's position";
  return ToProto(*r, r->map->projection());
}

absl::StatusOr<v1::GoalResolution> GoalGateway::Resolve(std::string_view authorization, const v1::GoalRequest& request) {
  if (auto p = auth_->Authorize(authorization, auth::Role::kRider); !p.ok()) return p.status();
  return ResolveAuthorized(request);
}

absl::StatusOr<v1::GoalRecord> GoalGateway::Submit(std::string_view authorization, const v1::GoalRequest& request) {
  auto principal = auth_->Authorize(authorization, auth::Role::kRider);
  if (!principal.ok()) return principal.status();
  if (request.has_options() && principal->role != auth::Role::kOperator) {
    return absl::PermissionDeniedError("only operator tokens may set mission options; riders get the gateway's");
  }
  auto pilot = PilotOf(request.vehicle_id());
  if (!pilot.ok()) return pilot.status();
  auto resolution = ResolveAuthorized(request);
  if (!resolution.ok()) return resolution.status();

  v1::GoalRecord record;
  record.set_id(GoalStore::NewId());
  record.set_vehicle_id(request.vehicle_id().empty() ? options_.default_vehicle : request.vehicle_id());
  *record.mutable_request() = request;
  *record.mutable_resolution() = *resolution;
  *record.mutable_created() = google::protobuf::util::TimeUtil::GetCurrentTime();
  if (resolution->ambiguous() && !request.accept_ambiguous() && request.landmark_id().empty()) {
    record.set_state(v1::GOAL_STATE_NEEDS_CHOICE);
  } else {
    v1::StartMissionRequest start;
    *start.mutable_goal()->mutable_xy() = resolution->goal_xy();
    start.mutable_goal()->set_description(resolution->description());
    start.mutable_goal()->set_landmark_id(resolution->landmark().landmark().id());
    if (request.has_options()) {
      *start.mutable_options() = request.options();
    } else {
      absl::MutexLock lock(&mission_mu_);
      *start.mutable_options() = mission_options_;
    }
    v1::MissionStatus status;
    auto ctx = rpc::MakeClientContext(options_.deadline);
    if (auto s = rpc::FromGrpcStatus((*pilot)->StartMission(ctx.get(), start, &status),
                                     "pilot of " + record.vehicle_id());
        !s.ok()) {
      return s;
    }
    status.mutable_estimate()->clear_particles();
    record.set_mission_id(status.mission_id());
    record.set_state(v1::GOAL_STATE_SUBMITTED);
    *record.mutable_mission() = std::move(status);
  }
  const StoredGoal row{record.id(), record.vehicle_id(), record.mission_id(), record.state(),
                       absl::ToUnixMillis(absl::Now()), record.SerializeAsString()};
  if (auto s = store_->Put(row); !s.ok()) {
    // Not acknowledged, so not left running.
    if (!record.mission_id().empty()) {
      v1::CancelMissionRequest cancel;
      cancel.set_mission_id(record.mission_id());
      v1::MissionStatus ignored;
      auto ctx = rpc::MakeClientContext(options_.deadline);
      (void)(*pilot)->CancelMission(ctx.get(), cancel, &ignored);
    }
    return s;
  }
  ALTPILOT_LOG(INFO) << "goal " << record.id() << " by " << principal->name << ": '" << resolution->description()
                     << "' -> " << v1::GoalState_Name(record.state()) << " " << record.mission_id();
  return record;
}

absl::StatusOr<v1::GoalRecord> GoalGateway::Get(std::string_view authorization, const v1::GetGoalRequest& request) {
  if (auto p = auth_->Authorize(authorization, auth::Role::kRider); !p.ok()) return p.status();
  if (request.id().empty()) return absl::InvalidArgumentError("give the goal id that Submit returned");
  auto row = store_->Get(request.id());
  if (!row.ok()) return row.status();
  v1::GoalRecord record;
  if (!record.ParseFromString(row->payload)) {
    return absl::DataLossError(absl::StrCat("the stored goal ", request.id(), " cannot be read"));
  }
  if (record.mission_id().empty()) return record;
  auto pilot = PilotOf(record.vehicle_id());
  if (!pilot.ok()) {
    record.set_mission_error(std::string(pilot.status().message()));
    return record;
  }
  v1::GetMissionRequest get;
  get.set_mission_id(record.mission_id());
  v1::MissionStatus status;
  auto ctx = rpc::MakeClientContext(options_.deadline);
  if (auto s = rpc::FromGrpcStatus((*pilot)->GetMission(ctx.get(), get, &status), "pilot of " + record.vehicle_id());
      !s.ok()) {
    record.set_mission_error(std::string(s.message()));  // the stored record still answers
    return record;
  }
  status.mutable_estimate()->clear_particles();
  *record.mutable_mission() = std::move(status);
  return record;
}

absl::StatusOr<v1::ListLandmarksResponse> GoalGateway::ListLandmarks(std::string_view authorization,
                                                                     const v1::ListLandmarksRequest& request) {
  if (auto p = auth_->Authorize(authorization, auth::Role::kRider); !p.ok()) return p.status();
  v1::ListLandmarksRequest req = request;
  if (req.limit() == 0 || req.limit() > kMaxListLimit) req.set_limit(kMaxListLimit);
  return CallMap<v1::ListLandmarksResponse>(
      [&](grpc::ClientContext* c, v1::ListLandmarksResponse* r) { return map_rpc_->ListLandmarks(c, req, r); },
      options_.deadline, options_.map_service);
}

absl::StatusOr<v1::SearchLandmarksResponse> GoalGateway::SearchLandmarks(std::string_view authorization,
                                                                         const v1::SearchLandmarksRequest& request) {
  if (auto p = auth_->Authorize(authorization, auth::Role::kRider); !p.ok()) return p.status();
  if (request.k() > kMaxSearchK) return absl::InvalidArgumentError(absl::StrCat("k must be at most ", kMaxSearchK));
  if (request.query().size() > options_.resolver.max_text_chars) {
    return absl::InvalidArgumentError(absl::StrCat("the query is ", request.query().size(), " characters; at most ",
                                                   options_.resolver.max_text_chars));
  }
  return CallMap<v1::SearchLandmarksResponse>(
      [&](grpc::ClientContext* c, v1::SearchLandmarksResponse* r) { return map_rpc_->SearchLandmarks(c, request, r); },
      options_.deadline, options_.map_service);
}

absl::StatusOr<v1::Landmark> GoalGateway::CreateLandmark(std::string_view authorization,
                                                         const v1::CreateLandmarkRequest& request) {
  if (auto p = auth_->Authorize(authorization, auth::Role::kOperator); !p.ok()) return p.status();
  v1::CreateLandmarkRequest req = request;
  if (req.source() == v1::LANDMARK_SOURCE_UNSPECIFIED) req.set_source(v1::LANDMARK_SOURCE_USER);
  return CallMap<v1::Landmark>([&](grpc::ClientContext* c, v1::Landmark* r) { return map_rpc_->CreateLandmark(c, req, r); },
                               options_.deadline, options_.map_service);
}

absl::StatusOr<v1::Landmark> GoalGateway::UpdateLandmark(std::string_view authorization,
                                                         const v1::UpdateLandmarkRequest& request) {
  if (auto p = auth_->Authorize(authorization, auth::Role::kOperator); !p.ok()) return p.status();
  return CallMap<v1::Landmark>(
      [&](grpc::ClientContext* c, v1::Landmark* r) { return map_rpc_->UpdateLandmark(c, request, r); },
      options_.deadline, options_.map_service);
}

absl::StatusOr<v1::DeleteLandmarkResponse> GoalGateway::DeleteLandmark(std::string_view authorization,
                                                                       const v1::DeleteLandmarkRequest& request) {
  if (auto p = auth_->Authorize(authorization, auth::Role::kOperator); !p.ok()) return p.status();
  return CallMap<v1::DeleteLandmarkResponse>(
      [&](grpc::ClientContext* c, v1::DeleteLandmarkResponse* r) { return map_rpc_->DeleteLandmark(c, request, r); },
      options_.deadline, options_.map_service);
}

absl::StatusOr<v1::ListFindingsResponse> GoalGateway::ListFindings(std::string_view authorization,
                                                                   const v1::ListFindingsRequest& request) {
  if (auto p = auth_->Authorize(authorization, auth::Role::kOperator); !p.ok()) return p.status();
  return CallMap<v1::ListFindingsResponse>(
      [&](grpc::ClientContext* c, v1::ListFindingsResponse* r) { return map_rpc_->ListFindings(c, request, r); },
      options_.deadline, options_.map_service);
}

absl::StatusOr<v1::Finding> GoalGateway::ResolveFinding(std::string_view authorization,
                                                        v1::ResolveFindingRequest request) {
  auto p = auth_->Authorize(authorization, auth::Role::kOperator);
  if (!p.ok()) return p.status();
  request.set_resolved_by(p->name);
  return CallMap<v1::Finding>(
      [&](grpc::ClientContext* c, v1::Finding* r) { return map_rpc_->ResolveFinding(c, request, r); },
      options_.deadline, options_.map_service);
}

absl::StatusOr<v1::MapInfo> GoalGateway::GetMapInfo(std::string_view authorization,
                                                    const v1::GetMapInfoRequest& request) {
  if (auto p = auth_->Authorize(authorization, auth::Role::kRider); !p.ok()) return p.status();
  return CallMap<v1::MapInfo>([&](grpc::ClientContext* c, v1::MapInfo* r) { return map_rpc_->GetMapInfo(c, request, r); },
                              options_.deadline, options_.map_service);
}

absl::StatusOr<v1::RoadNetwork> GoalGateway::GetRoads(std::string_view authorization,
                                                      const v1::GetRoadsRequest& request) {
  if (auto p = auth_->Authorize(authorization, auth::Role::kRider); !p.ok()) return p.status();
  return CallMap<v1::RoadNetwork>(
      [&](grpc::ClientContext* c, v1::RoadNetwork* r) { return map_rpc_->GetRoads(c, request, r); }, options_.deadline,
      options_.map_service);
}

absl::StatusOr<v1::ListVehiclesResponse> GoalGateway::ListVehicles(std::string_view authorization,
                                                                   const v1::ListVehiclesRequest&) {
  if (auto p = auth_->Authorize(authorization, auth::Role::kRider); !p.ok()) return p.status();
  v1::ListVehiclesResponse out;
  for (const auto& [id, stub] : pilots_) out.add_vehicles()->set_id(id);
  return out;
}

absl::StatusOr<v1::VehicleHistory> GoalGateway::GetVehicleHistory(std::string_view authorization,
                                                                  const v1::GetVehicleHistoryRequest& request) {
  if (auto p = auth_->Authorize(authorization, auth::Role::kRider); !p.ok()) return p.status();
  if (auto pilot = PilotOf(request.vehicle_id()); !pilot.ok()) return pilot.status();
  const std::string& m = request.mission_id();
  const bool plain = m.size() <= 64 && std::all_of(m.begin(), m.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
  });
  if (!plain) return absl::InvalidArgumentError("mission_id: at most 64 of A-Z, a-z, 0-9, '_' and '-'");
  const std::string vehicle = request.vehicle_id().empty() ? options_.default_vehicle : request.vehicle_id();
  auto missions = MissionList(*history_, *store_, vehicle);
  if (!missions.ok()) return missions.status();
  auto out = history_->Get(vehicle, m);
  if (!out.ok() && !absl::IsNotFound(out.status())) return out.status();
  // Not in memory (an older mission, or one before the gateway started): the goal store's.
  std::string wanted = m;
  if (out.ok() && m.empty() && out->mission_id().empty() && !missions->empty()) wanted = missions->front().mission_id();
  if (!out.ok() || wanted != m) {
    const v1::MissionSummary* listed = nullptr;
    for (const auto& s : *missions) {
      if (s.mission_id() == wanted) listed = &s;
    }
    out = v1::VehicleHistory();
    if (auto row = store_->GetMission(vehicle, wanted); row.ok()) {  // kept, listed or older
      if (!out->ParseFromString(row->history)) {
        return absl::DataLossError(absl::StrCat("the kept history of mission ", wanted, " cannot be read"));
      }
    } else if (!absl::IsNotFound(row.status())) {
      return row.status();
    } else if (listed == nullptr) {
      return absl::NotFoundError(absl::StrCat("no mission '", wanted, "' kept or listed for ", vehicle, " (the last ",
                                              kListedMissions, " are listed)"));
    } else {  // listed by its goal only: its state, no track
      out->set_mission_id(wanted);
      out->set_state(listed->state());
    }
    out->set_vehicle_id(vehicle);
  }
  out->clear_missions();
  for (auto& s : *missions) *out->add_missions() = std::move(s);
  return out;
}

absl::StatusOr<std::unique_ptr<VehicleWatch>> GoalGateway::WatchVehicle(
    std::string_view authorization, const std::string& vehicle_id,
    std::function<void(const v1::MissionStatus&)> on_status) {
  if (auto p = auth_->Authorize(authorization, auth::Role::kRider); !p.ok()) return p.status();
  auto pilot = PilotOf(vehicle_id);
  if (!pilot.ok()) return pilot.status();
  return std::make_unique<VehicleWatch>(*pilot, std::move(on_status));
}

}  // namespace altpilot::goal_gateway::server
