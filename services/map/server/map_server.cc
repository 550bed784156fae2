#include "services/map/server/map_server.h"

#include <prometheus/counter.h>
#include <prometheus/gauge.h>
#include <prometheus/registry.h>

#include "absl/strings/str_cat.h"
#include "common/status_macros.h"
#include "services/map/landmark_store_factory.h"

namespace altpilot::map::server {
absl::StatusOr<MapServerConfig> MapServerConfigFrom(const Config& c) {
  MapServerConfig m;
  ALTPILOT_ASSIGN_OR_RETURN(m.server.address, c.GetString("server.address", absl::StrCat("127.0.0.1:", kDefaultMapPort)));
  ALTPILOT_ASSIGN_OR_RETURN(m.server.metrics_address,
                  c.GetString("server.metrics_address", absl::StrCat("127.0.0.1:", kDefaultMapMetricsPort)));
  int64_t max_bytes = 0;
  ALTPILOT_ASSIGN_OR_RETURN(max_bytes, c.GetInt("server.max_message_bytes", m.server.max_message_bytes));
  if (max_bytes < 1024 || max_bytes > (1LL << 30)) {
    return absl::InvalidArgumentError("server.max_message_bytes must be in [1 KiB, 1 GiB]");
  }
  m.server.max_message_bytes = static_cast<int>(max_bytes);
  m.server.name = "map service";
  ALTPILOT_ASSIGN_OR_RETURN(m.osm_path, c.GetString("map.osm", ""));
  ALTPILOT_ASSIGN_OR_RETURN(m.import_landmarks, c.GetBool("map.import_landmarks", true));
  ALTPILOT_ASSIGN_OR_RETURN(m.map.sample_spacing_m, c.GetDouble("map.sample_spacing_m", m.map.sample_spacing_m));
  ALTPILOT_ASSIGN_OR_RETURN(m.map.max_extent_km, c.GetDouble("map.max_extent_km", m.map.max_extent_km));
  ALTPILOT_ASSIGN_OR_RETURN(m.map.max_segment_km, c.GetDouble("map.max_segment_km", m.map.max_segment_km));
  ALTPILOT_ASSIGN_OR_RETURN(m.map.roads.lane_width_m, c.GetDouble("map.lane_width_m", m.map.roads.lane_width_m));
  ALTPILOT_ASSIGN_OR_RETURN(m.map.roads.extra_highways, c.GetStringList("map.extra_highways", {}));
  ALTPILOT_ASSIGN_OR_RETURN(m.limits.load_dirs, c.GetStringList("map.load_dirs", {}));
  for (const std::string& dir : m.limits.load_dirs) {
    if (dir.empty()) return absl::InvalidArgumentError("map.load_dirs: an entry is empty");
  }
  if (auto s = ValidateMapOptions(m.map); !s.ok()) return s;
  ALTPILOT_ASSIGN_OR_RETURN(m.store_path, c.GetString("landmarks.store", m.store_path));
  ALTPILOT_ASSIGN_OR_RETURN(m.limits.audit_auto_apply, c.GetBool("audit.auto_apply", false));
  ALTPILOT_ASSIGN_OR_RETURN(m.limits.audit_auto_apply_confidence,
                            c.GetDouble("audit.auto_apply_confidence", m.limits.audit_auto_apply_confidence));
  if (!(m.limits.audit_auto_apply_confidence >= 0.5 && m.limits.audit_auto_apply_confidence <= 1)) {
    return absl::InvalidArgumentError("audit.auto_apply_confidence must be in [0.5, 1]");
  }
  ALTPILOT_ASSIGN_OR_RETURN(m.encoder.kind, c.GetString("text_encoder.kind", m.encoder.kind));
  int64_t dim = 0;
  ALTPILOT_ASSIGN_OR_RETURN(dim, c.GetInt("text_encoder.dimension", m.encoder.dimension));
  if (dim < 16 || dim > 8192) return absl::InvalidArgumentError("text_encoder.dimension must be in [16, 8192]");
  m.encoder.dimension = static_cast<int>(dim);
  int64_t workers = 0;
  ALTPILOT_ASSIGN_OR_RETURN(workers, c.GetInt("server.workers", m.limits.worker_threads));
  if (workers < 1 || workers > 64) return absl::InvalidArgumentError("server.workers must be in [1, 64]");
  m.limits.worker_threads = static_cast<int>(workers);
  return m;
}

absl::StatusOr<std::unique_ptr<MapServer>> MapServer::Start(const MapServerConfig& config) {
  auto store = OpenLandmarkStore(config.store_path);
  if (!store.ok()) return store.status();
  auto encoder = text::MakeTextEncoder(config.encoder);
  if (!encoder.ok()) return encoder.status();
  auto catalog = LandmarkCatalog::Create(std::move(*store), std::shared_ptr<const text::TextEncoder>(std::move(*encoder)));
  if (!catalog.ok()) return catalog.status();
  std::unique_ptr<MapServer> s(new MapServer());
  s->state_ = std::make_unique<MapState>(std::move(*catalog), config.map);
  if (!config.osm_path.empty()) {
    auto m = s->state_->Load(config.osm_path, config.import_landmarks);
    if (!m.ok()) return m.status();
  }
  // The audit's series (docs/landmark_audit.md), in the registry the server exports.
  auto registry = std::make_shared<prometheus::Registry>();
  AuditMetrics audit;
  auto& batches = prometheus::BuildCounter()
                      .Name("altpilot_audit_evidence_batches_total")
                      .Help("Landmark audit evidence batches received, by outcome")
                      .Register(*registry);
  audit.batches = &batches.Add({{"outcome", "stored"}});
  audit.duplicates = &batches.Add({{"outcome", "duplicate"}});
  audit.applied = &prometheus::BuildCounter()
                       .Name("altpilot_audit_applied_total")
                       .Help("Audit findings accepted into the landmark store (operator or policy)")
                       .Register(*registry)
                       .Add({});
  auto& open = prometheus::BuildGauge()
                   .Name("altpilot_audit_open_findings")
                   .Help("Open landmark audit findings, by kind")
                   .Register(*registry);
  for (FindingKind k : {FindingKind::kMissing, FindingKind::kMisplaced, FindingKind::kMislabeled,
                        FindingKind::kCandidateNew}) {
    audit.open_findings[k] = &open.Add({{"kind", std::string(FindingKindName(k))}});
  }
  s->service_ = std::make_unique<MapGrpcService>(s->state_.get(), config.limits, audit);
  rpc::ServerOptions server_options = config.server;
  server_options.name = "map service";
  server_options.health_names = {v1::MapService::service_full_name()};
  auto runner = rpc::ServerRunner::Start(server_options, {s->service_.get()}, registry);
  if (!runner.ok()) return runner.status();
  s->runner_ = std::move(*runner);
  // altpilot_landmarks: the store's landmark count, kept by its change stream (a listener only
  // adds to a gauge: it runs under the catalog's write lock).
  prometheus::Gauge* count = &prometheus::BuildGauge()
                                  .Name("altpilot_landmarks")
                                  .Help("Landmarks in the map service's store")
                                  .Register(s->runner_->registry())
                                  .Add({});
  MapState* state = s->state_.get();
  count->Set(static_cast<double>(state->catalog().size()));
  auto token = state->catalog().Subscribe(state->catalog().revision(), [count](const LandmarkChange& c) {
    if (c.kind == LandmarkChange::Kind::kCreated) count->Increment();
    if (c.kind == LandmarkChange::Kind::kDeleted) count->Decrement();
  });
  if (token.ok()) s->count_subscription_ = *token;
  return s;
}

MapServer::~MapServer() {
  if (state_ && count_subscription_ != 0) state_->catalog().Unsubscribe(count_subscription_);
  if (runner_) {
    runner_->Shutdown();
    runner_->Wait();
  }
}

}  // namespace altpilot::map::server
