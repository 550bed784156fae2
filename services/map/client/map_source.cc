#include "services/map/client/map_source.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "absl/strings/str_cat.h"
#include "common/atomic_file.h"
#include "common/logging.h"
#include "common/rpc/client.h"
#include "common/rpc/status.h"

namespace altpilot::map::client {
namespace {

// A watch stream lives this long, then reconnects from the last revision (every call has a deadline).
constexpr auto kWatchLifetime = std::chrono::minutes(10);

Landmark FromProto(const v1::Landmark& l) {
  Landmark out;
  out.id = l.id();
  out.position = {l.position().lat(), l.position().lon()};
  out.tag = l.tag();
  out.osm_ref = l.osm_ref();
  out.revision = l.revision();
  return out;
}

constexpr char kCacheFormat[] = "altpilot-landmark-cache/1";

}  // namespace

MapSource::MapSource(MapSourceOptions options) : options_(std::move(options)) {
  channel_ = rpc::MakeChannel(options_.map_service);
  map_rpc_ = v1::MapService::NewStub(channel_);
  {
    absl::MutexLock lock(&mu_);
    snapshot_.landmarks = std::make_shared<const std::map<std::string, map::Landmark>>();
    if (options_.mirror_landmarks && !options_.landmarks_cache.empty()) LoadCache();
  }
  if (!options_.mirror_landmarks) return;
  feed_ = std::thread([this] { Feed(); });
  if (!options_.landmarks_cache.empty()) persist_ = std::thread([this] { PersistLoop(); });
}

MapSource::~MapSource() {
  {
    absl::MutexLock lock(&mu_);
    stopping_ = true;
    if (watch_ctx_ != nullptr) watch_ctx_->TryCancel();
  }
  if (feed_.joinable()) feed_.join();
  if (persist_.joinable()) persist_.join();
}

void MapSource::LoadCache() {
  std::ifstream in(options_.landmarks_cache);
  if (!in) return;  // none yet
  std::stringstream text;
  text << in.rdbuf();
  const auto j = nlohmann::json::parse(text.str(), nullptr, false);
  auto landmarks = std::make_shared<std::map<std::string, Landmark>>();
  uint64_t revision = 0;
  try {
    if (!j.is_object() || j.value("format", "") != kCacheFormat) throw std::runtime_error("not a landmark cache");
    if (j.value("map_service", "") != options_.map_service) {
      // Another map service's landmarks (the car moved to another edge): not ours to start from.
      ALTPILOT_LOG(WARNING) << "map source: landmark cache " << options_.landmarks_cache << " is of "
                            << j.value("map_service", "") << ", not " << options_.map_service
                            << "; mirroring from revision 0";
      return;
    }
    revision = j.at("revision").get<uint64_t>();
    for (const auto& l : j.at("landmarks")) {
      Landmark lm;
      lm.id = l.at("id").get<std::string>();
      lm.position = {l.at("lat").get<double>(), l.at("lon").get<double>()};
      lm.tag = l.at("tag").get<std::string>();
      lm.osm_ref = l.value("osm_ref", "");
      lm.revision = l.value("revision", uint64_t{0});
      (*landmarks)[lm.id] = std::move(lm);
    }
  } catch (const std::exception& e) {
    // A cache is only a head start: a damaged one is ignored (and rewritten) rather than trusted.
    ALTPILOT_LOG(WARNING) << "map source: landmark cache " << options_.landmarks_cache << " is unreadable (" << e.what()
                          << "); mirroring from the map service from revision 0";
    return;
  }
  snapshot_.revision = revision;
  snapshot_.landmarks = std::move(landmarks);
  ALTPILOT_LOG(INFO) << "map source: " << snapshot_.landmarks->size() << " landmarks at revision " << revision
                     << " from the cache " << options_.landmarks_cache;
}

void MapSource::WriteCache(const LandmarkSnapshot& snapshot) const {
  nlohmann::json landmarks = nlohmann::json::array();
  for (const auto& [id, l] : *snapshot.landmarks) {
    nlohmann::json e = {{"id", id}, {"lat", l.position.lat}, {"lon", l.position.lon}, {"tag", l.tag},
                        {"revision", l.revision}};
    if (!l.osm_ref.empty()) e["osm_ref"] = l.osm_ref;
    landmarks.push_back(std::move(e));
  }
  const nlohmann::json j = {{"format", kCacheFormat},
                            {"map_service", options_.map_service},
                            {"revision", snapshot.revision},
                            {"landmarks", std::move(landmarks)}};
  if (auto s = WriteFileAtomically(options_.landmarks_cache, j.dump()); !s.ok()) {
    ALTPILOT_LOG(WARNING) << "map source: cannot write the landmark cache: " << s.message();
  }
}

void MapSource::PersistLoop() {
  for (;;) {
    LandmarkSnapshot snapshot;
    bool stopping = false;
    {
      absl::MutexLock lock(&mu_);
      const auto wake = [this]() ABSL_SHARED_LOCKS_REQUIRED(mu_) { return dirty_ || stopping_; };
      mu_.Await(absl::Condition(&wake));
      // Batch the changes of one interval into one write (a replay of thousands is one file).
      const auto stop = [this]() ABSL_SHARED_LOCKS_REQUIRED(mu_) { return stopping_; };
      mu_.AwaitWithTimeout(absl::Condition(&stop), absl::FromChrono(options_.cache_interval));
      stopping = stopping_;
      if (!dirty_) {
        if (stopping) return;
        continue;
      }
      dirty_ = false;
      snapshot = snapshot_;
    }
    WriteCache(snapshot);
    if (stopping) return;
  }
}

absl::StatusOr<std::pair<std::shared_ptr<const RoadMap>, uint64_t>> MapSource::Map() {
  v1::MapInfo info;
  auto ctx = rpc::MakeClientContext(options_.deadline);
  const grpc::Status st = map_rpc_->GetMapInfo(ctx.get(), v1::GetMapInfoRequest(), &info);
  std::string path = options_.map_path;
  uint64_t revision = 0;
  if (st.ok()) {
    revision = info.landmark_revision();
    if (path.empty()) path = info.path();
  } else if (path.empty() || (st.error_code() != grpc::StatusCode::UNAVAILABLE &&
                                st.error_code() != grpc::StatusCode::DEADLINE_EXCEEDED)) {
    // With a local map the car drives on without the map service: refused (UNAVAILABLE) or, on a
    // link that drops packets, silent (DEADLINE_EXCEEDED). Anything else is a real error.
    return rpc::FromGrpcStatus(st, absl::StrCat("map service at ", options_.map_service));
  }
  // Cached by path and modification time: a map service that loads another map (or a file
  // rewritten in place) gives a new map to sessions started afterwards.
  std::error_code ec;
  const auto mtime = std::filesystem::last_write_time(path, ec);
  if (ec) {
    return absl::NotFoundError(
        absl::StrCat("map file '", path, "' (", options_.map_path.empty() ? "reported by the map service" : "map_path",
                     ") is not readable here: ", ec.message(), "; give localization a local copy with map_path"));
  }
  const std::string key = absl::StrCat(path, "@", mtime.time_since_epoch().count());
  absl::MutexLock lock(&map_mu_);
  if (map_ == nullptr || key != map_key_) {
    auto loaded = RoadMap::Load(path);
    if (!loaded.ok()) return loaded.status();
    map_ = *loaded;
    map_key_ = key;
    ALTPILOT_LOG(INFO) << "map source: map " << path << " loaded (" << map_->stats().edges << " edges)";
  }
  return std::make_pair(map_, revision);
}

absl::StatusOr<LandmarkSnapshot> MapSource::Landmarks(uint64_t revision) {
  if (!options_.mirror_landmarks) {
    return absl::FailedPreconditionError("this map source does not mirror landmarks (mirror_landmarks is off)");
  }
  absl::MutexLock lock(&mu_);
  const auto caught_up = [this, revision]() ABSL_SHARED_LOCKS_REQUIRED(mu_) { return snapshot_.revision >= revision; };
  if (!mu_.AwaitWithTimeout(absl::Condition(&caught_up), absl::FromChrono(options_.catch_up))) {
    return absl::UnavailableError(absl::StrCat("the landmark mirror is at revision ", snapshot_.revision,
                                               " but the map service is at ", revision, " (", options_.map_service,
                                               " is slow or unreachable); retry, or give the session its landmarks"));
  }
  return snapshot_;
}

LandmarkSnapshot MapSource::Latest() const {
  absl::MutexLock lock(&mu_);
  return snapshot_;
}

void MapSource::Apply(const v1::LandmarkChange& change) {
  auto next = std::make_shared<std::map<std::string, Landmark>>(*snapshot_.landmarks);
  if (change.kind() == v1::LandmarkChange::DELETED) {
    next->erase(change.landmark_id());
  } else {
    (*next)[change.landmark_id()] = FromProto(change.landmark());
  }
  snapshot_.landmarks = std::move(next);
  snapshot_.revision = std::max(snapshot_.revision, change.revision());
  dirty_ = true;
}

void MapSource::Feed() {
  auto backoff = std::chrono::milliseconds(100);
  while (true) {
    grpc::ClientContext ctx;
    ctx.set_deadline(std::chrono::system_clock::now() + kWatchLifetime);
    v1::WatchLandmarksRequest req;
    {
      absl::MutexLock lock(&mu_);
      if (stopping_) return;
      req.set_after_revision(snapshot_.revision);
      watch_ctx_ = &ctx;
    }
    auto reader = map_rpc_->WatchLandmarks(&ctx, req);
    v1::LandmarkChange change;
    bool any = false;
    while (reader->Read(&change)) {
      absl::MutexLock lock(&mu_);
      Apply(change);
      any = true;
    }
    const grpc::Status st = reader->Finish();
    absl::MutexLock lock(&mu_);
    watch_ctx_ = nullptr;
    if (stopping_) return;
    if (st.error_code() == grpc::StatusCode::OUT_OF_RANGE) {
      // The map service's store is behind the mirror (a new or restored store).
      ALTPILOT_LOG(WARNING) << "map source: " << st.error_message() << "; mirroring again from revision 0";
      snapshot_.revision = 0;
      snapshot_.landmarks = std::make_shared<const std::map<std::string, map::Landmark>>();
      dirty_ = true;
      continue;
    }
    if (any) backoff = std::chrono::milliseconds(100);
    if (st.error_code() != grpc::StatusCode::DEADLINE_EXCEEDED) {
      ALTPILOT_LOG(WARNING) << "map source: landmark stream from " << options_.map_service
                            << " ended: " << st.error_message() << "; reconnecting in " << backoff.count() << " ms";
    }
    // Sleep interruptibly: the destructor sets stopping_.
    const auto stop = [this]() ABSL_SHARED_LOCKS_REQUIRED(mu_) { return stopping_; };
    mu_.AwaitWithTimeout(absl::Condition(&stop), absl::FromChrono(backoff));
    if (stopping_) return;
    backoff = std::min(backoff * 2, std::chrono::milliseconds(2000));
  }
}

}  // namespace altpilot::map::client
