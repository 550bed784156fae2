#include "services/localization/server/localization_grpc_service.h"

#include <optional>

#include "absl/strings/str_cat.h"
#include "common/rpc/latest_value_writer.h"
#include "common/rpc/reactors.h"
#include "common/rpc/status.h"
#include "services/localization/server/serialization.h"

namespace altpilot::localization::server {
namespace {

constexpr size_t kMaxSessionIdChars = 128;
constexpr int kMaxGivenLandmarks = 100000;

}  // namespace

LocalizationGrpcService::LocalizationGrpcService(std::shared_ptr<map::client::MapSource> source, LocalizerOptions defaults,
                                                 LocalizationServiceLimits limits)
    : source_(std::move(source)),
      defaults_(std::move(defaults)),
      limits_(limits),
      executor_(std::make_unique<rpc::BoundedExecutor>(limits.workers, limits.max_queued)) {}

LocalizationGrpcService::~LocalizationGrpcService() {
  executor_.reset();
  absl::MutexLock lock(&mu_);
  for (auto& [id, s] : sessions_) s->Close();
}

absl::StatusOr<std::shared_ptr<Session>> LocalizationGrpcService::Find(const std::string& id) {
  absl::MutexLock lock(&mu_);
  auto it = sessions_.find(id);
  if (it == sessions_.end()) {
    return absl::NotFoundError(absl::StrCat("unknown session '", id, "'; start one with Initialize"));
  }
  return it->second;
}

absl::Status LocalizationGrpcService::MakeRoom() {
  if (sessions_.size() < static_cast<size_t>(limits_.max_sessions)) return absl::OkStatus();
  const auto now = std::chrono::steady_clock::now();
  for (auto it = sessions_.begin(); it != sessions_.end(); ++it) {
    if (now - it->second->last_used() > limits_.idle_timeout) {
      it->second->Close();
      sessions_.erase(it);
      return absl::OkStatus();
    }
  }
  return absl::ResourceExhaustedError(
      absl::StrCat(limits_.max_sessions, " sessions are open and none is idle; close one with CloseSession"));
}

absl::Status LocalizationGrpcService::DoInitialize(const v1::InitializeRequest& req, v1::PoseEstimate* resp) {
  if (req.session_id().size() > kMaxSessionIdChars) {
    return absl::InvalidArgumentError(absl::StrCat("session_id is longer than ", kMaxSessionIdChars, " characters"));
  }
  if (req.start_case() == v1::InitializeRequest::START_NOT_SET) {
    return absl::InvalidArgumentError("give a start: global = true, or around = a pose with covariance");
  }
  // Settings first: a bad request is refused for what it says, whatever the map service's state.
  if (auto options = FromProto(req.config(), defaults_); !options.ok()) return options.status();
  const auto& given = req.config().landmarks();
  if (given.size() > kMaxGivenLandmarks) {
    return absl::InvalidArgumentError(absl::StrCat(given.size(), " landmarks given; at most ", kMaxGivenLandmarks));
  }
  auto map = source_->Map();
  if (!map.ok()) return map.status();
  std::vector<LandmarkEntry> entries;
  uint64_t revision = 0;
  if (req.config().use_given_landmarks()) {
    auto e = GivenEntries(req.config());
    if (!e.ok()) return e.status();
    entries = std::move(*e);
  } else {
    auto snapshot = source_->Landmarks(map->second);
    if (!snapshot.ok()) return snapshot.status();
    entries = ToEntries(*snapshot, *map->first);
    revision = snapshot->revision;
  }
  auto localizer = StartLocalizer(req, defaults_, map->first, std::move(entries));
  if (!localizer.ok()) return localizer.status();

  auto session_source = req.config().use_given_landmarks() ? nullptr : source_;
  absl::MutexLock lock(&mu_);
  std::string id = req.session_id();
  if (id.empty()) {
    do {
      id = absl::StrCat("loc-", next_id_++);
    } while (sessions_.count(id) > 0);
  }
  if (auto it = sessions_.find(id); it != sessions_.end()) {
    it->second->Close();  // a restart: watchers of the old filter end
    sessions_.erase(it);
  } else if (auto s = MakeRoom(); !s.ok()) {
    return s;
  }
  auto session = std::make_shared<Session>(id, std::move(*localizer), session_source, revision, 0.0);
  sessions_[id] = session;
  *resp = session->Current();
  return absl::OkStatus();
}

grpc::ServerUnaryReactor* LocalizationGrpcService::Initialize(grpc::CallbackServerContext* ctx,
                                                              const v1::InitializeRequest* req,
                                                              v1::PoseEstimate* resp) {
  return rpc::FinishOnExecutor(
      *executor_, ctx, [this, req, resp] { return DoInitialize(*req, resp); },
      "localization is busy (queue full); retry");
}

grpc::ServerUnaryReactor* LocalizationGrpcService::Update(grpc::CallbackServerContext* ctx,
                                                          const v1::UpdateRequest* req, v1::PoseEstimate* resp) {
  return rpc::FinishOnExecutor(
      *executor_, ctx,
      [this, req, resp]() -> absl::Status {
        auto session = Find(req->session_id());
        if (!session.ok()) return session.status();
        auto e = (*session)->Update(*req);
        if (!e.ok()) return e.status();
        *resp = std::move(*e);
        return absl::OkStatus();
      },
      "localization is busy (queue full); skip this frame's update or retry");
}

grpc::ServerWriteReactor<v1::PoseEstimate>* LocalizationGrpcService::Watch(grpc::CallbackServerContext*,
                                                                           const v1::WatchRequest* req) {
  auto session = Find(req->session_id());
  if (!session.ok()) {
    return new rpc::FinishedWriteReactor<v1::PoseEstimate>(rpc::ToGrpcStatus(session.status()));
  }
  std::shared_ptr<Session> s = *session;
  using Writer = rpc::LatestValueWriter<v1::PoseEstimate>;
  return new Writer(
      [s](Writer::Offer offer, Writer::End end) {
        return s->Subscribe(std::move(offer), [end] { end(grpc::Status::OK); });
      },
      [s](int token) { s->Unsubscribe(token); });
}

grpc::ServerUnaryReactor* LocalizationGrpcService::CloseSession(grpc::CallbackServerContext* ctx,
                                                                const v1::CloseSessionRequest* req,
                                                                v1::CloseSessionResponse*) {
  std::shared_ptr<Session> session;
  {
    absl::MutexLock lock(&mu_);
    auto it = sessions_.find(req->session_id());
    if (it == sessions_.end()) {
      return rpc::FinishNow(ctx, absl::NotFoundError(absl::StrCat("unknown session '", req->session_id(), "'")));
    }
    session = it->second;
    sessions_.erase(it);
  }
  session->Close();
  return rpc::FinishNow(ctx, absl::OkStatus());
}

}  // namespace altpilot::localization::server
