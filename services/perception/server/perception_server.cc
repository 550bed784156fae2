#include "services/perception/server/perception_server.h"

#include "absl/strings/str_cat.h"
#include "common/status_macros.h"
#include "services/perception/feature_image_encoder.h"

namespace altpilot::perception::server {
absl::StatusOr<PerceptionServerConfig> PerceptionServerConfigFrom(const Config& c) {
  PerceptionServerConfig p;
  ALTPILOT_ASSIGN_OR_RETURN(p.server.address, c.GetString("server.address", absl::StrCat("127.0.0.1:", kDefaultPerceptionPort)));
  ALTPILOT_ASSIGN_OR_RETURN(p.server.metrics_address,
                  c.GetString("server.metrics_address", absl::StrCat("127.0.0.1:", kDefaultPerceptionMetricsPort)));
  int64_t bytes = 0, workers = 0, dim = 0, max_points = 0;
  ALTPILOT_ASSIGN_OR_RETURN(bytes, c.GetInt("server.max_message_bytes", p.server.max_message_bytes));
  if (bytes < 1024 || bytes > (1LL << 30)) return absl::InvalidArgumentError("server.max_message_bytes must be in [1 KiB, 1 GiB]");
  p.server.max_message_bytes = static_cast<int>(bytes);
  ALTPILOT_ASSIGN_OR_RETURN(workers, c.GetInt("server.workers", p.workers));
  if (workers < 1 || workers > 64) return absl::InvalidArgumentError("server.workers must be in [1, 64]");
  p.workers = static_cast<int>(workers);
  ALTPILOT_ASSIGN_OR_RETURN(p.text_encoder.kind, c.GetString("text_encoder.kind", p.text_encoder.kind));
  ALTPILOT_ASSIGN_OR_RETURN(dim, c.GetInt("text_encoder.dimension", p.text_encoder.dimension));
  if (dim < 16 || dim > 8192) return absl::InvalidArgumentError("text_encoder.dimension must be in [16, 8192]");
  p.text_encoder.dimension = static_cast<int>(dim);
  ALTPILOT_ASSIGN_OR_RETURN(p.image_encoder, c.GetString("image_encoder.kind", p.image_encoder));
  if (p.image_encoder != "feature_image") {
    return absl::InvalidArgumentError(absl::StrCat("image_encoder.kind '", p.image_encoder,
                                                   "' is unknown; available: feature_image (the camera delivers "
                                                   "vision-language features)"));
  }
  LandmarkScoreOptions& score = p.perception.score;
  std::string score_kind = score.score == LandmarkScoreOptions::Score::kSoftmax ? "softmax" : "cosine";
  ALTPILOT_ASSIGN_OR_RETURN(score_kind, c.GetString("matching.score", score_kind));
  if (score_kind != "softmax" && score_kind != "cosine") {
    return absl::InvalidArgumentError(absl::StrCat("matching.score '", score_kind, "' is unknown; softmax or cosine"));
  }
  score.score = score_kind == "softmax" ? LandmarkScoreOptions::Score::kSoftmax : LandmarkScoreOptions::Score::kCosine;
  ALTPILOT_ASSIGN_OR_RETURN(score.temperature, c.GetDouble("matching.temperature", score.temperature));
  BevOptions& b = p.perception.bev;
  ALTPILOT_ASSIGN_OR_RETURN(b.length_m, c.GetDouble("bev.length_m", b.length_m));
  ALTPILOT_ASSIGN_OR_RETURN(b.width_m, c.GetDouble("bev.width_m", b.width_m));
  ALTPILOT_ASSIGN_OR_RETURN(b.x_min_m, c.GetDouble("bev.x_min_m", b.x_min_m));
  ALTPILOT_ASSIGN_OR_RETURN(b.resolution_m, c.GetDouble("bev.resolution_m", b.resolution_m));
  ALTPILOT_ASSIGN_OR_RETURN(max_points, c.GetInt("max_points", static_cast<int64_t>(p.perception.max_points)));
  if (max_points < 1) return absl::InvalidArgumentError("max_points must be >= 1");
  p.perception.max_points = static_cast<size_t>(max_points);
  if (auto s = ValidatePerceptionOptions(p.perception); !s.ok()) return s;
  return p;
}

absl::StatusOr<std::shared_ptr<const Perception>> MakePerception(const PerceptionServerConfig& config,
                                                                 std::shared_ptr<const text::TextEncoder> text) {
  if (text == nullptr) return absl::InvalidArgumentError("perception needs a text encoder");
  auto image = std::make_shared<const FeatureImageEncoder>(text->dimension());
  auto p = Perception::Create(config.perception, image, std::move(text));
  if (!p.ok()) return p.status();
  return std::shared_ptr<const Perception>(std::move(*p));
}

absl::StatusOr<std::unique_ptr<PerceptionServer>> PerceptionServer::Start(const PerceptionServerConfig& config) {
  auto text = text::MakeTextEncoder(config.text_encoder);
  if (!text.ok()) return text.status();
  std::shared_ptr<const text::TextEncoder> shared_text(std::move(*text));
  auto perception = MakePerception(config, shared_text);
  if (!perception.ok()) return perception.status();
  std::unique_ptr<PerceptionServer> s(new PerceptionServer());
  s->service_ = std::make_unique<PerceptionGrpcService>(*perception, shared_text, config.workers);
  rpc::ServerOptions named = config.server;
  named.name = "perception service";
  named.health_names = {v1::PerceptionService::service_full_name()};
  auto runner = rpc::ServerRunner::Start(named, {s->service_.get()});
  if (!runner.ok()) return runner.status();
  s->runner_ = std::move(*runner);
  return s;
}

PerceptionServer::~PerceptionServer() {
  if (runner_) {
    runner_->Shutdown();
    runner_->Wait();
  }
}

}  // namespace altpilot::perception::server
