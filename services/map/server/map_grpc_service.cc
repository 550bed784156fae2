#include "services/map/server/map_grpc_service.h"

#include <algorithm>
#include <deque>
#include <filesystem>

#include <openssl/evp.h>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "common/rpc/reactors.h"
#include "common/logging.h"
#include "common/rpc/status.h"
#include "services/map/client/evidence_codec.h"
#include "services/map/geojson.h"
#include "services/map/server/serialization.h"

namespace altpilot::map::server {
namespace {

const geo::MapProjection* ProjectionOf(const std::shared_ptr<const RoadMap>& m) {
  return m ? &m->projection() : nullptr;
}

absl::Status CheckCount(int64_t value, int64_t max, const char* field) {
  if (value < 1 || value > max) {
    return absl::InvalidArgumentError(absl::StrCat(field, " must be in [1, ", max, "], got ", value));
  }
  return absl::OkStatus();
}

// Streams landmark changes to one client, read from the store's compacted change log a page at
// a time: the next page is read when the last of the previous one is written, so a replay of any
// length holds one page in memory, and a slow client falls behind without being cut off. The
// catalog's listener is called under its write lock, after the commit, in revision order: a
// reactor that is idle has sent everything before it, so it sends that change as it is (no store
// read on the write path); a busy one ignores it and finds it in the store when it next reads.
// Owned by gRPC; deletes itself in OnDone.
class WatchReactor : public grpc::ServerWriteReactor<v1::LandmarkChange> {
 public:
  WatchReactor(MapState* state, uint64_t after, size_t page) : state_(state), page_size_(page), last_sent_(after) {
    auto sub = state_->catalog().Watch(after, [this](const LandmarkChange& change) { Committed(change); });
    absl::MutexLock lock(&mu_);
    if (!sub.ok()) {
      FinishLocked(rpc::ToGrpcStatus(sub.status()));
      return;
    }
    subscription_ = *sub;
    WriteNextLocked();
  }

  void OnWriteDone(bool ok) override {
    absl::MutexLock lock(&mu_);
    writing_ = false;
    if (!ok) {
      FinishLocked(grpc::Status(grpc::StatusCode::CANCELLED, "client went away"));
      return;
    }
    WriteNextLocked();
  }

  void OnCancel() override {
    absl::MutexLock lock(&mu_);
    FinishLocked(grpc::Status::CANCELLED);
  }

  void OnDone() override {
    int sub;
    {
      absl::MutexLock lock(&mu_);
      sub = subscription_;
    }
    if (sub) state_->catalog().Unsubscribe(sub);
    delete this;
  }

 private:
  void Committed(const LandmarkChange& change) {
    absl::MutexLock lock(&mu_);
    // Busy, or not yet through the log: the change is in the store for the next read. Idle and
    // caught up: everything before it was sent (a change at or before last_sent_ was in the
    // last page read).
    if (writing_ || finished_ || !caught_up_ || change.revision <= last_sent_) return;
    page_.push_back(change);
    WriteNextLocked();
  }

  void WriteNextLocked() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) {
    if (writing_ || finished_) return;
    if (page_.empty()) {
      auto more = state_->catalog().ChangesSince(last_sent_, page_size_);
      if (!more.ok()) {
        FinishLocked(rpc::ToGrpcStatus(more.status()));
        return;
      }
      // A short page is the end of the log as of this read; commits after it reach Committed.
      caught_up_ = more->size() < page_size_;
      page_.assign(std::make_move_iterator(more->begin()), std::make_move_iterator(more->end()));
    }
    if (page_.empty()) return;  // caught up: the next commit wakes us
    last_sent_ = page_.front().revision;
    current_ = ToProto(page_.front(), ProjectionOf(state_->CurrentOrNull()));
    page_.pop_front();
    writing_ = true;
    StartWrite(&current_);
  }

  void FinishLocked(const grpc::Status& status) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) {
    if (finished_) return;
    finished_ = true;
    Finish(status);
  }

  MapState* state_;
  const size_t page_size_;
  absl::Mutex mu_;
  int subscription_ ABSL_GUARDED_BY(mu_) = 0;
  bool writing_ ABSL_GUARDED_BY(mu_) = false;
  bool finished_ ABSL_GUARDED_BY(mu_) = false;
  uint64_t last_sent_ ABSL_GUARDED_BY(mu_);
  bool caught_up_ ABSL_GUARDED_BY(mu_) = false;
  std::deque<LandmarkChange> page_ ABSL_GUARDED_BY(mu_);
  v1::LandmarkChange current_ ABSL_GUARDED_BY(mu_);
};

}  // namespace

MapGrpcService::MapGrpcService(MapState* state, MapServiceLimits limits, AuditMetrics metrics)
    : state_(state),
      limits_(limits),
      metrics_(std::move(metrics)),
      executor_(std::make_unique<rpc::BoundedExecutor>(limits.worker_threads, limits.max_queued)) {}

MapGrpcService::~MapGrpcService() = default;

void MapGrpcService::UpdateFindingGauges() {
  if (metrics_.open_findings.empty()) return;
  std::map<FindingKind, int> open;
  for (const Finding& f : state_->catalog().Findings(std::nullopt, {}, false)) ++open[f.kind];
  for (const auto& [kind, gauge] : metrics_.open_findings) gauge->Set(open[kind]);
}

grpc::ServerUnaryReactor* MapGrpcService::Offload(grpc::CallbackServerContext* ctx,
                                                  std::function<absl::Status()> work) {
  return rpc::FinishOnExecutor(*executor_, ctx, std::move(work),
                               "map service is busy (work queue full); retry with backoff");
}

absl::StatusOr<geo::LatLon> MapGrpcService::ResolvePosition(const v1::LatLon* ll, const v1::Point2* xy,
                                                             const char* field) const {
  if (ll) return FromProto(*ll, field);
  if (!xy) return absl::InvalidArgumentError(absl::StrCat(field, ": give position (lat/lon) or position_map (x/y)"));
  auto p = FromProto(*xy, field);
  if (!p.ok()) return p.status();
  auto m = state_->Current();
  if (!m.ok()) {
    return absl::FailedPreconditionError(
        absl::StrCat(field, ": a map-frame position needs a loaded map; give lat/lon instead"));
  }
  return (*m)->projection().ToLatLonChecked(*p);
}

namespace {

absl::Status CheckLoadPath(const std::string& path, const std::vector<std::string>& load_dirs) {
  if (load_dirs.empty()) return absl::OkStatus();
  const auto refused = [&] {
    return absl::PermissionDeniedError(absl::StrCat("LoadMap reads only files under the map service's map.load_dirs (",
                                                    absl::StrJoin(load_dirs, ", "), ")"));
  };
  std::error_code ec;
  const std::filesystem::path resolved = std::filesystem::weakly_canonical(path, ec);
  if (ec) return refused();
  for (const std::string& dir : load_dirs) {
    const std::filesystem::path root = std::filesystem::weakly_canonical(dir, ec);
    if (ec) continue;
    const auto [end, _] = std::mismatch(root.begin(), root.end(), resolved.begin(), resolved.end());
    if (end == root.end()) return absl::OkStatus();
  }
  return refused();
}

// The landmark id a create with this request id makes: the same for every retry, and distinct
// request ids cannot collide (SHA-256). "lm_r" keeps them apart from the store's own "lm_" ids.
absl::StatusOr<std::string> IdForRequest(const std::string& request_id) {
  const bool printable = std::none_of(request_id.begin(), request_id.end(), [](char c) {
    return static_cast<unsigned char>(c) < 0x20 || c == 0x7f;
  });
  if (request_id.size() > 64 || !printable) {
    return absl::InvalidArgumentError("request_id must be 1 to 64 printable characters");
  }
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int n = 0;
  EVP_Digest(request_id.data(), request_id.size(), digest, &n, EVP_sha256(), nullptr);
  std::string id = "lm_r";
  for (int i = 0; i < 12; ++i) absl::StrAppend(&id, absl::Hex(digest[i], absl::kZeroPad2));
  return id;
}

}  // namespace

grpc::ServerUnaryReactor* MapGrpcService::LoadMap(grpc::CallbackServerContext* ctx, const v1::LoadMapRequest* req,
                                                  v1::MapInfo* resp) {
  if (auto s = CheckLoadPath(req->path(), limits_.load_dirs); !s.ok()) return rpc::FinishNow(ctx, s);
  return Offload(ctx, [this, req, resp]() -> absl::Status {
    auto m = state_->Load(req->path(), req->import_landmarks());
    if (!m.ok()) return m.status();
    *resp = ToMapInfo(**m);
    resp->set_landmark_revision(state_->catalog().revision());
    return absl::OkStatus();
  });
}

grpc::ServerUnaryReactor* MapGrpcService::GetMapInfo(grpc::CallbackServerContext* ctx, const v1::GetMapInfoRequest*,
                                                     v1::MapInfo* resp) {
  auto m = state_->Current();
  if (m.ok()) {
    *resp = ToMapInfo(**m);
    resp->set_landmark_revision(state_->catalog().revision());
  }
  return rpc::FinishNow(ctx, m.status());
}

grpc::ServerUnaryReactor* MapGrpcService::GetRoads(grpc::CallbackServerContext* ctx, const v1::GetRoadsRequest* req,
                                                   v1::RoadNetwork* resp) {
  auto m = state_->Current();
  if (!m.ok()) return rpc::FinishNow(ctx, m.status());
  const RoadGraph& g = (*m)->graph();
  std::vector<int> edges;
  if (req->has_box()) {
    auto box = FromProto(req->box(), "box");
    if (!box.ok()) return rpc::FinishNow(ctx, box.status());
    edges = (*m)->index().EdgesInBox(*box);
  } else {
    edges.resize(g.edges.size());
    for (size_t i = 0; i < edges.size(); ++i) edges[i] = static_cast<int>(i);
  }
  // Serializing the whole network is milliseconds of work: off the callback thread.
  return Offload(ctx, [map = *m, edges = std::move(edges), resp]() -> absl::Status {
    const RoadGraph& graph = map->graph();
    std::vector<bool> node_used(graph.nodes.size(), false);
    for (int e : edges) {
      *resp->add_edges() = ToProto(graph.edges[e], e);
      node_used[graph.edges[e].from] = node_used[graph.edges[e].to] = true;
    }
    for (size_t n = 0; n < graph.nodes.size(); ++n) {
      if (!node_used[n]) continue;
      auto* node = resp->add_nodes();
      node->set_id(static_cast<uint32_t>(n));
      *node->mutable_position() = ToProto(graph.nodes[n].position);
      node->set_osm_node_id(graph.nodes[n].osm_id);
      node->set_degree(graph.nodes[n].degree);
    }
    return absl::OkStatus();
  });
}

grpc::ServerUnaryReactor* MapGrpcService::NearestRoadPoint(grpc::CallbackServerContext* ctx,
                                                           const v1::NearestRoadPointRequest* req,
                                                           v1::RoadPoint* resp) {
  auto m = state_->Current();
  if (!m.ok()) return rpc::FinishNow(ctx, m.status());
  auto p = FromProto(req->position(), "position");
  if (!p.ok()) return rpc::FinishNow(ctx, p.status());
  if (!std::isfinite(req->max_distance_m()) || req->max_distance_m() < 0) {
    return rpc::FinishNow(ctx, absl::InvalidArgumentError("max_distance_m must be a finite number >= 0"));
  }
  auto rp = (*m)->index().Nearest(*p, req->max_distance_m());
  if (!rp) {
    return rpc::FinishNow(ctx, absl::NotFoundError(absl::StrCat("no road within ", req->max_distance_m(), " m of (", p->x(),
                                                      ", ", p->y(), ")")));
  }
  *resp = ToProto(*rp, (*m)->graph());
  return rpc::FinishNow(ctx, absl::OkStatus());
}

grpc::ServerUnaryReactor* MapGrpcService::ClosestRoadPoints(grpc::CallbackServerContext* ctx,
                                                            const v1::ClosestRoadPointsRequest* req,
                                                            v1::ClosestRoadPointsResponse* resp) {
  auto m = state_->Current();
  if (!m.ok()) return rpc::FinishNow(ctx, m.status());
  auto pose = FromProto(req->pose(), "pose");
  if (!pose.ok()) return rpc::FinishNow(ctx, pose.status());
  if (auto s = CheckCount(req->count(), limits_.max_closest_points, "count"); !s.ok()) return rpc::FinishNow(ctx, s);
  for (const auto& p : (*m)->index().ClosestSamples(pose->translation(), static_cast<int>(req->count()))) {
    *resp->add_points() = ToProto(p);
  }
  resp->set_sample_spacing_m((*m)->index().sample_spacing_m());
  return rpc::FinishNow(ctx, absl::OkStatus());
}

grpc::ServerUnaryReactor* MapGrpcService::NearestIntersection(grpc::CallbackServerContext* ctx,
                                                              const v1::NearestIntersectionRequest* req,
                                                              v1::Intersection* resp) {
  auto m = state_->Current();
  if (!m.ok()) return rpc::FinishNow(ctx, m.status());
  auto p = FromProto(req->position(), "position");
  if (!p.ok()) return rpc::FinishNow(ctx, p.status());
  auto hit = (*m)->index().NearestIntersection(*p);
  if (!hit) return rpc::FinishNow(ctx, absl::NotFoundError("the map has no intersection (no node of degree >= 3)"));
  const RoadNode& n = (*m)->graph().nodes[hit->node];
  resp->set_node_id(hit->node);
  *resp->mutable_position() = ToProto(n.position);
  resp->set_degree(n.degree);
  resp->set_distance_m(hit->distance_m);
  return rpc::FinishNow(ctx, absl::OkStatus());
}

grpc::ServerUnaryReactor* MapGrpcService::ListIntersections(grpc::CallbackServerContext* ctx,
                                                            const v1::ListIntersectionsRequest* req,
                                                            v1::ListIntersectionsResponse* resp) {
  auto m = state_->Current();
  if (!m.ok()) return rpc::FinishNow(ctx, m.status());
  const MapStats& st = (*m)->stats();
  Box box{st.bbox_map.min - Eigen::Vector2d(1e3, 1e3), st.bbox_map.max + Eigen::Vector2d(1e3, 1e3)};
  if (req->has_box()) {
    auto b = FromProto(req->box(), "box");
    if (!b.ok()) return rpc::FinishNow(ctx, b.status());
    box = *b;
  }
  for (int n : (*m)->index().IntersectionsInBox(box)) {
    auto* out = resp->add_intersections();
    out->set_node_id(n);
    *out->mutable_position() = ToProto((*m)->graph().nodes[n].position);
    out->set_degree((*m)->graph().nodes[n].degree);
  }
  return rpc::FinishNow(ctx, absl::OkStatus());
}

grpc::ServerUnaryReactor* MapGrpcService::SampleRoadPoses(grpc::CallbackServerContext* ctx,
                                                          const v1::SampleRoadPosesRequest* req,
                                                          v1::SampleRoadPosesResponse* resp) {
  auto m = state_->Current();
  if (!m.ok()) return rpc::FinishNow(ctx, m.status());
  if (auto s = CheckCount(req->count(), limits_.max_sample_poses, "count"); !s.ok()) return rpc::FinishNow(ctx, s);
  for (const auto& p : (*m)->SamplePoses(static_cast<int>(req->count()), req->seed(), req->both_directions())) {
    *resp->add_poses() = ToProto(p);
  }
  return rpc::FinishNow(ctx, absl::OkStatus());
}

grpc::ServerUnaryReactor* MapGrpcService::CreateLandmark(grpc::CallbackServerContext* ctx,
                                                         const v1::CreateLandmarkRequest* req, v1::Landmark* resp) {
  auto pos = ResolvePosition(req->has_position() ? &req->position() : nullptr,
                             req->has_position_map() ? &req->position_map() : nullptr, "position");
  if (!pos.ok()) return rpc::FinishNow(ctx, pos.status());
  Landmark lm;
  lm.position = *pos;
  lm.tag = req->tag();
  lm.source = FromProto(req->source(), LandmarkSource::kUser);
  if (!req->request_id().empty()) {
    auto id = IdForRequest(req->request_id());
    if (!id.ok()) return rpc::FinishNow(ctx, id.status());
    lm.id = *id;
  }
  if (auto s = ValidateLandmark(lm); !s.ok()) return rpc::FinishNow(ctx, s);
  return Offload(ctx, [this, lm, resp]() -> absl::Status {
    auto c = lm.id.empty() ? state_->catalog().Add(lm) : state_->catalog().AddOnce(lm);
    if (!c.ok() && absl::IsAlreadyExists(c.status()) && !lm.id.empty()) {
      // A retry of a create that went through: the first call's landmark (as it is now).
      auto first = state_->catalog().Get(lm.id);
      if (first.ok()) {
        *resp = ToProto(*first, ProjectionOf(state_->CurrentOrNull()));
        return absl::OkStatus();
      }
    }
    if (!c.ok()) return c.status();
    *resp = ToProto(c->landmark, ProjectionOf(state_->CurrentOrNull()));
    return absl::OkStatus();
  });
}

grpc::ServerUnaryReactor* MapGrpcService::GetLandmark(grpc::CallbackServerContext* ctx,
                                                      const v1::GetLandmarkRequest* req, v1::Landmark* resp) {
  if (req->id().empty()) return rpc::FinishNow(ctx, absl::InvalidArgumentError("id is empty"));
  auto lm = state_->catalog().Get(req->id());
  if (lm.ok()) *resp = ToProto(*lm, ProjectionOf(state_->CurrentOrNull()));
  return rpc::FinishNow(ctx, lm.status());
}

grpc::ServerUnaryReactor* MapGrpcService::UpdateLandmark(grpc::CallbackServerContext* ctx,
                                                         const v1::UpdateLandmarkRequest* req, v1::Landmark* resp) {
  auto existing = state_->catalog().Get(req->id());
  if (!existing.ok()) return rpc::FinishNow(ctx, existing.status());
  Landmark lm = *existing;
  auto wants = [&](const char* field, bool set) {
    if (req->update_mask().empty()) return set;
    for (const auto& f : req->update_mask()) {
      if (f == field) return true;
    }
    return false;
  };
  for (const auto& f : req->update_mask()) {
    if (f != "tag" && f != "position" && f != "position_map") {
      return rpc::FinishNow(ctx, absl::InvalidArgumentError(absl::StrCat("update_mask: unknown field '", f,
                                                               "' (tag, position, position_map)")));
    }
  }
  if (wants("tag", !req->tag().empty())) lm.tag = req->tag();
  const bool ll = wants("position", req->has_position());
  const bool xy = wants("position_map", req->has_position_map());
  if (ll || xy) {
    auto pos = ResolvePosition(ll ? &req->position() : nullptr, xy ? &req->position_map() : nullptr, "position");
    if (!pos.ok()) return rpc::FinishNow(ctx, pos.status());
    lm.position = *pos;
  }
  if (auto s = ValidateLandmark(lm); !s.ok()) return rpc::FinishNow(ctx, s);
  return Offload(ctx, [this, lm, resp]() -> absl::Status {
    auto c = state_->catalog().Update(lm);
    if (!c.ok()) return c.status();
    *resp = ToProto(c->landmark, ProjectionOf(state_->CurrentOrNull()));
    return absl::OkStatus();
  });
}

grpc::ServerUnaryReactor* MapGrpcService::DeleteLandmark(grpc::CallbackServerContext* ctx,
                                                         const v1::DeleteLandmarkRequest* req,
                                                         v1::DeleteLandmarkResponse* resp) {
  if (req->id().empty()) return rpc::FinishNow(ctx, absl::InvalidArgumentError("id is empty"));
  return Offload(ctx, [this, req, resp]() -> absl::Status {
    auto c = state_->catalog().Remove(req->id());
    if (!c.ok()) return c.status();
    resp->set_revision(c->revision);
    return absl::OkStatus();
  });
}

grpc::ServerUnaryReactor* MapGrpcService::ListLandmarks(grpc::CallbackServerContext* ctx,
                                                        const v1::ListLandmarksRequest* req,
                                                        v1::ListLandmarksResponse* resp) {
  const auto current = state_->CurrentOrNull();
  std::optional<LatLonBox> box;
  if (req->has_box()) {
    auto b = FromProto(req->box(), "box");
    if (!b.ok()) return rpc::FinishNow(ctx, b.status());
    box = *b;
  } else if (req->has_box_map()) {
    if (!current) return rpc::FinishNow(ctx, absl::FailedPreconditionError("box_map needs a loaded map; give box (lat/lon)"));
    auto b = FromProto(req->box_map(), "box_map");
    if (!b.ok()) return rpc::FinishNow(ctx, b.status());
    // The lat/lon box enclosing the map-frame box (exact for listing up to the frame's tiny skew).
    const auto& proj = current->projection();
    const geo::LatLon corners[4] = {proj.ToLatLon(b->min), proj.ToLatLon(b->max),
                                    proj.ToLatLon({b->min.x(), b->max.y()}), proj.ToLatLon({b->max.x(), b->min.y()})};
    LatLonBox llb{corners[0], corners[0]};
    for (const auto& c : corners) {
      llb.min = {std::min(llb.min.lat, c.lat), std::min(llb.min.lon, c.lon)};
      llb.max = {std::max(llb.max.lat, c.lat), std::max(llb.max.lon, c.lon)};
    }
    box = llb;
  }
  if (req->limit() > static_cast<uint32_t>(limits_.max_list)) {
    return rpc::FinishNow(ctx, absl::InvalidArgumentError(absl::StrCat("limit must be <= ", limits_.max_list)));
  }
  const size_t limit = req->limit() ? req->limit() : limits_.default_list;
  bool truncated = false;
  for (const auto& lm : state_->catalog().List(box, limit, &truncated)) {
    *resp->add_landmarks() = ToProto(lm, ProjectionOf(current));
  }
  resp->set_truncated(truncated);
  return rpc::FinishNow(ctx, absl::OkStatus());
}

grpc::ServerUnaryReactor* MapGrpcService::SearchLandmarks(grpc::CallbackServerContext* ctx,
                                                          const v1::SearchLandmarksRequest* req,
                                                          v1::SearchLandmarksResponse* resp) {
  if (req->query().size() > 1024) return rpc::FinishNow(ctx, absl::InvalidArgumentError("query is longer than 1024 bytes"));
  const int k = req->k() ? static_cast<int>(req->k()) : 10;
  if (auto s = CheckCount(k, limits_.max_search_k, "k"); !s.ok()) return rpc::FinishNow(ctx, s);
  // A phrase seen for the first time is encoded through WordNet (up to a few ms): off the callback thread.
  return Offload(ctx, [this, req, resp, k]() -> absl::Status {
    auto results = state_->catalog().Search(req->query(), k);
    if (!results.ok()) return results.status();
    const auto current = state_->CurrentOrNull();
    for (const auto& r : *results) {
      auto* out = resp->add_results();
      *out->mutable_landmark() = ToProto(r.landmark, ProjectionOf(current));
      out->set_score(r.score);
    }
    resp->set_encoder(state_->catalog().encoder_key());
    return absl::OkStatus();
  });
}

grpc::ServerUnaryReactor* MapGrpcService::ReportLandmarkEvidence(grpc::CallbackServerContext* ctx,
                                                                 const v1::ReportLandmarkEvidenceRequest* req,
                                                                 v1::ReportLandmarkEvidenceResponse* resp) {
  if (req->batches_size() > limits_.max_evidence_batches) {
    return rpc::FinishNow(ctx, absl::InvalidArgumentError(absl::StrCat(
                                   "at most ", limits_.max_evidence_batches, " batches per request; send the rest in another")));
  }
  std::vector<EvidenceBatch> batches;
  batches.reserve(static_cast<size_t>(req->batches_size()));
  for (const auto& b : req->batches()) batches.push_back(client::EvidenceFromProto(b));
  return Offload(ctx, [this, resp, batches = std::move(batches)]() -> absl::Status {
    auto r = state_->catalog().ReportEvidence(batches);
    if (!r.ok()) return r.status();
    resp->set_accepted(static_cast<uint32_t>(r->accepted));
    resp->set_duplicates(static_cast<uint32_t>(r->duplicates));
    if (metrics_.batches) metrics_.batches->Increment(r->accepted);
    if (metrics_.duplicates) metrics_.duplicates->Increment(r->duplicates);
    if (limits_.audit_auto_apply && r->accepted > 0) {
      auto applied = state_->catalog().AutoApply(limits_.audit_auto_apply_confidence);
      if (!applied.ok()) {
        ALTPILOT_LOG(WARNING) << "audit auto-apply: " << applied.status();
      } else if (metrics_.applied) {
        metrics_.applied->Increment(*applied);
      }
    }
    if (r->accepted > 0) UpdateFindingGauges();
    return absl::OkStatus();
  });
}

grpc::ServerUnaryReactor* MapGrpcService::ListFindings(grpc::CallbackServerContext* ctx,
                                                       const v1::ListFindingsRequest* req,
                                                       v1::ListFindingsResponse* resp) {
  std::optional<LatLonBox> box;
  if (req->has_box()) {
    auto b = FromProto(req->box(), "box");
    if (!b.ok()) return rpc::FinishNow(ctx, b.status());
    box = *b;
  }
  std::vector<FindingKind> kinds;
  for (int k : req->kinds()) {
    auto kind = FromProto(static_cast<v1::FindingKind>(k));
    if (!kind.ok()) return rpc::FinishNow(ctx, kind.status());
    kinds.push_back(*kind);
  }
  const bool include_resolved = req->include_resolved();
  return Offload(ctx, [this, box, kinds, include_resolved, resp]() -> absl::Status {
    const auto current = state_->CurrentOrNull();
    const geo::MapProjection* projection = current ? &current->projection() : nullptr;
    for (const Finding& f : state_->catalog().Findings(box, kinds, include_resolved)) {
      *resp->add_findings() = ToProto(f, projection);
    }
    return absl::OkStatus();
  });
}

grpc::ServerUnaryReactor* MapGrpcService::ResolveFinding(grpc::CallbackServerContext* ctx,
                                                         const v1::ResolveFindingRequest* req, v1::Finding* resp) {
  if (req->id().empty() || req->id().size() > 200) {
    return rpc::FinishNow(ctx, absl::InvalidArgumentError("id must be 1-200 characters"));
  }
  if (req->decision() != v1::ResolveFindingRequest::ACCEPT && req->decision() != v1::ResolveFindingRequest::REJECT) {
    return rpc::FinishNow(ctx, absl::InvalidArgumentError("decision must be ACCEPT or REJECT"));
  }
  return Offload(ctx, [this, req, resp]() -> absl::Status {
    auto f = state_->catalog().ResolveFinding(req->id(), req->decision() == v1::ResolveFindingRequest::ACCEPT,
                                              req->resolved_by());
    if (!f.ok()) return f.status();
    const auto current = state_->CurrentOrNull();
    *resp = ToProto(*f, current ? &current->projection() : nullptr);
    if (f->status == FindingStatus::kAccepted && metrics_.applied) metrics_.applied->Increment();
    UpdateFindingGauges();
    return absl::OkStatus();
  });
}

grpc::ServerUnaryReactor* MapGrpcService::ImportGeoJson(grpc::CallbackServerContext* ctx,
                                                        const v1::ImportGeoJsonRequest* req,
                                                        v1::ImportGeoJsonResponse* resp) {
  return Offload(ctx, [this, req, resp]() -> absl::Status {
    auto lms = LandmarksFromGeoJson(req->geojson(), FromProto(req->source(), LandmarkSource::kUser));
    if (!lms.ok()) return lms.status();
    auto r = state_->catalog().Import(*lms);
    if (!r.ok()) return r.status();
    resp->set_created(r->created);
    resp->set_updated(r->updated);
    return absl::OkStatus();
  });
}

grpc::ServerUnaryReactor* MapGrpcService::ExportGeoJson(grpc::CallbackServerContext* ctx,
                                                        const v1::ExportGeoJsonRequest* req,
                                                        v1::ExportGeoJsonResponse* resp) {
  std::optional<LatLonBox> box;
  if (req->has_box()) {
    auto b = FromProto(req->box(), "box");
    if (!b.ok()) return rpc::FinishNow(ctx, b.status());
    box = *b;
  }
  return Offload(ctx, [this, box, resp]() -> absl::Status {
    resp->set_geojson(LandmarksToGeoJson(state_->catalog().List(box, 0)));
    return absl::OkStatus();
  });
}

grpc::ServerWriteReactor<v1::LandmarkChange>* MapGrpcService::WatchLandmarks(grpc::CallbackServerContext*,
                                                                             const v1::WatchLandmarksRequest* req) {
  return new WatchReactor(state_, req->after_revision(), static_cast<size_t>(limits_.watch_page));
}

}  // namespace altpilot::map::server
