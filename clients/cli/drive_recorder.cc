#include "clients/cli/drive_recorder.h"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/descriptor.pb.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>
#include <thread>
#include <utility>

#include "absl/strings/str_cat.h"
#include "common/grid/grid_codec.h"
#include "common/lidar/scan_codec.h"
#include "foxglove/foxglove.pb.h"

namespace altpilot::cli {
namespace {

void AddFile(const google::protobuf::FileDescriptor* file, std::set<std::string>* seen,
             google::protobuf::FileDescriptorSet* set) {
  if (!seen->insert(file->name()).second) return;
  for (int i = 0; i < file->dependency_count(); ++i) AddFile(file->dependency(i), seen, set);
  file->CopyTo(set->add_file());
}

uint64_t Nanos(double seconds) { return seconds > 0 ? static_cast<uint64_t>(std::llround(seconds * 1e9)) : 0; }

void Stamp(double seconds, google::protobuf::Timestamp* t) {
  const uint64_t ns = Nanos(seconds);
  t->set_seconds(static_cast<int64_t>(ns / 1000000000ULL));
  t->set_nanos(static_cast<int32_t>(ns % 1000000000ULL));
}

void SetPose(double x, double y, double z, double yaw, foxglove::Pose* p) {
  p->mutable_position()->set_x(x);
  p->mutable_position()->set_y(y);
  p->mutable_position()->set_z(z);
  p->mutable_orientation()->set_z(std::sin(yaw / 2));
  p->mutable_orientation()->set_w(std::cos(yaw / 2));
}

void Field(foxglove::PointCloud* c, const char* name, uint32_t offset) {
  auto* f = c->add_fields();
  f->set_name(name);
  f->set_offset(offset);
  f->set_type(foxglove::PackedElementField::FLOAT32);
}

void AppendFloat(std::string* out, float v) {
  char b[4];
  std::memcpy(b, &v, 4);
  out->append(b, 4);
}

}  // namespace

std::string FileDescriptorSetOf(const google::protobuf::Descriptor* type) {
  google::protobuf::FileDescriptorSet set;
  std::set<std::string> seen;
  AddFile(type->file(), &seen, &set);
  return set.SerializeAsString();
}

absl::StatusOr<std::unique_ptr<DriveRecorder>> DriveRecorder::Open(const std::string& path, const RecordingInfo& info) {
  auto writer = mcap::Writer::Open(path);
  if (!writer.ok()) return writer.status();
  std::unique_ptr<DriveRecorder> r(new DriveRecorder());
  r->writer_ = std::move(*writer);
  r->landmarks_ = info.landmarks;
  if (absl::Status s = r->writer_->AddMetadata("altpilot.drive", info.settings); !s.ok()) return s;
  if (!info.given_map_path.empty()) {
    std::ifstream in(info.given_map_path, std::ios::binary);
    if (!in) return absl::NotFoundError(absl::StrCat("record: cannot read the given map ", info.given_map_path));
    std::stringstream bytes;
    bytes << in.rdbuf();
    mcap::Attachment a;
    a.name = "given_map.osm";
    a.media_type = "application/vnd.openstreetmap.data+xml";
    a.data = bytes.str();
    if (absl::Status s = r->writer_->Attach(a); !s.ok()) return s;
  }
  const std::pair<const char*, const google::protobuf::Descriptor*> channels[] = {
      {"/tf", foxglove::FrameTransform::descriptor()},
      {"/lidar", foxglove::PointCloud::descriptor()},
      {"/esdf", foxglove::Grid::descriptor()},
      {"/particles", foxglove::PointCloud::descriptor()},
      {"/estimate/pose", foxglove::PoseInFrame::descriptor()},
      {"/truth/pose", foxglove::PoseInFrame::descriptor()},
      {"/route", foxglove::PosesInFrame::descriptor()},
      {"/trajectory", foxglove::PosesInFrame::descriptor()},
      {"/vehicle/frame", v1::SensorFrame::descriptor()},
      {"/perception/result", v1::PerceptionResult::descriptor()},
      {"/localization/initialize", v1::InitializeRequest::descriptor()},
      {"/localization/update", v1::UpdateRequest::descriptor()},
      {"/localization/estimate", v1::PoseEstimate::descriptor()},
      {"/mission/status", v1::MissionStatus::descriptor()},
      {"/map/landmarks", v1::ListLandmarksResponse::descriptor()},
  };
  for (const auto& [topic, type] : channels) {
    if (absl::Status s = r->Channel(topic, type); !s.ok()) return s;
  }
  DriveRecorder* raw = r.get();
  r->writer_thread_ = std::thread([raw] { raw->WriteLoop(); });
  return r;
}

absl::Status DriveRecorder::Channel(const std::string& topic, const google::protobuf::Descriptor* type) {
  auto schema = schemas_.find(type->full_name());
  if (schema == schemas_.end()) {
    auto id = writer_->AddSchema(type->full_name(), "protobuf", FileDescriptorSetOf(type));
    if (!id.ok()) return id.status();
    schema = schemas_.emplace(type->full_name(), *id).first;
  }
  auto id = writer_->AddChannel(schema->second, topic, "protobuf");
  if (!id.ok()) return id.status();
  channels_[topic] = *id;
  return absl::OkStatus();
}

absl::Status DriveRecorder::Put(const std::string& topic, uint64_t time_ns, const google::protobuf::Message& message) {
  if (!error_.ok()) return error_;
  absl::Status s = writer_->Write(channels_.at(topic), time_ns, time_ns, message.SerializeAsString());
  if (!s.ok()) error_ = s;
  return s;
}

void DriveRecorder::PutPose2(const v1::Pose2& p, double time_s, const char* frame, const char* topic) {
  const uint64_t t = Nanos(time_s);
  foxglove::FrameTransform tf;
  Stamp(time_s, tf.mutable_timestamp());
  tf.set_parent_frame_id("map");
  tf.set_child_frame_id(frame);
  tf.mutable_translation()->set_x(p.x());
  tf.mutable_translation()->set_y(p.y());
  tf.mutable_rotation()->set_z(std::sin(p.theta() / 2));
  tf.mutable_rotation()->set_w(std::cos(p.theta() / 2));
  (void)Put("/tf", t, tf);
  foxglove::PoseInFrame pose;
  Stamp(time_s, pose.mutable_timestamp());
  pose.set_frame_id("map");
  SetPose(p.x(), p.y(), 0, p.theta(), pose.mutable_pose());
  (void)Put(topic, t, pose);
}

void DriveRecorder::OnTick(const pilot::server::TickRecord& record) {
  if (record.frame == nullptr || record.status == nullptr) return;
  {
    absl::MutexLock lock(&mu_);
    if (closed_) return;
    if (queue_.size() >= kMaxQueuedTicks) {
      ++dropped_;
      return;
    }
  }
  Tick t;  // copied outside the lock: the writer thread keeps going meanwhile
  if (record.initialize != nullptr) t.initialize = *record.initialize;
  t.frame = *record.frame;
  if (record.perception != nullptr) t.perception = *record.perception;
  if (record.update != nullptr) t.update = *record.update;
  if (record.estimate != nullptr) t.estimate = *record.estimate;
  t.status = *record.status;
  absl::MutexLock lock(&mu_);
  if (!closed_) queue_.push_back(std::move(t));
}

void DriveRecorder::WriteLoop() {
  const auto ready = [this]() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) { return closed_ || !queue_.empty(); };
  while (true) {
    Tick t;
    {
      absl::MutexLock lock(&mu_);
      mu_.Await(absl::Condition(&ready));
      if (queue_.empty()) return;  // closed and drained
      t = std::move(queue_.front());
      queue_.pop_front();
    }
    Record(t);
  }
}

DriveRecorder::~DriveRecorder() { (void)Close(); }

uint64_t DriveRecorder::messages() {
  absl::MutexLock lock(&mu_);
  return closed_ && !writer_thread_.joinable() ? writer_->message_count() : 0;
}

uint64_t DriveRecorder::dropped_ticks() {
  absl::MutexLock lock(&mu_);
  return dropped_;
}

void DriveRecorder::Record(const Tick& rec) {
  if (!error_.ok()) return;
  const struct {
    const v1::InitializeRequest* initialize;
    const v1::SensorFrame* frame;
    const v1::PerceptionResult* perception;
    const v1::UpdateRequest* update;
    const v1::PoseEstimate* estimate;
    const v1::MissionStatus* status;
  } tick{rec.initialize ? &*rec.initialize : nullptr, &rec.frame, rec.perception ? &*rec.perception : nullptr,
         rec.update ? &*rec.update : nullptr, rec.estimate ? &*rec.estimate : nullptr, &rec.status};
  const double time_s = tick.frame->time_s();
  const uint64_t t = Nanos(time_s);
  if (!wrote_landmarks_) {
    (void)Put("/map/landmarks", t, landmarks_);
    wrote_landmarks_ = true;
  }
  if (tick.initialize != nullptr) (void)Put("/localization/initialize", t, *tick.initialize);
  // The scan goes once, as Foxglove's point cloud (x, y, z, intensity, ring, azimuth: every
  // array of the scan, bit for bit, a packed scan as perception unpacks it); the frame keeps the
  // rest (extrinsics, camera, odometry).
  // The recorder unpacks what the drive's own simulator packed; the bound only keeps a corrupt
  // point count from allocating without limit (a VLP-16 scan holds ~30,000 points).
  constexpr uint64_t kMaxRecordedPoints = uint64_t{1} << 22;
  v1::LidarScan unpacked;  // a float scan is read in place; a corrupt packed one is kept as sent
  const bool unpack = !tick.frame->lidar().points_q_zstd().empty() &&
                      lidar::UnpackScan(tick.frame->lidar(), kMaxRecordedPoints, "frame.lidar", &unpacked).ok();
  const v1::LidarScan& scan = unpack ? unpacked : tick.frame->lidar();
  const int n = scan.x_size();
  const bool packed =
      n > 0 && scan.y_size() == n && scan.z_size() == n && (scan.intensity_size() == n || scan.intensity_size() == 0) &&
      (scan.ring_size() == n || scan.ring_size() == 0) && (scan.azimuth_size() == n || scan.azimuth_size() == 0);
  if (packed) {
    v1::SensorFrame frame = *tick.frame;
    v1::LidarScan* l = frame.mutable_lidar();
    l->clear_x(), l->clear_y(), l->clear_z(), l->clear_intensity(), l->clear_ring(), l->clear_azimuth();
    l->clear_points_q_zstd(), l->clear_quantum_m(), l->clear_point_count();
    (void)Put("/vehicle/frame", t, frame);
    foxglove::PointCloud cloud;
    Stamp(time_s, cloud.mutable_timestamp());
    cloud.set_frame_id("base_link");
    const auto& ex = scan.extrinsics();
    SetPose(ex.translation().x(), ex.translation().y(), ex.translation().z(), ex.yaw(), cloud.mutable_pose());
    uint32_t stride = 12;
    Field(&cloud, "x", 0);
    Field(&cloud, "y", 4);
    Field(&cloud, "z", 8);
    if (scan.intensity_size() == n) Field(&cloud, "intensity", stride), stride += 4;
    if (scan.ring_size() == n) {
      auto* f = cloud.add_fields();
      f->set_name("ring");
      f->set_offset(stride);
      f->set_type(foxglove::PackedElementField::UINT32);
      stride += 4;
    }
    if (scan.azimuth_size() == n) Field(&cloud, "azimuth", stride), stride += 4;
    cloud.set_point_stride(stride);
    std::string data;
    data.reserve(static_cast<size_t>(n) * stride);
    for (int i = 0; i < n; ++i) {
      AppendFloat(&data, scan.x(i));
      AppendFloat(&data, scan.y(i));
      AppendFloat(&data, scan.z(i));
      if (scan.intensity_size() == n) AppendFloat(&data, scan.intensity(i));
      if (scan.ring_size() == n) {
        char b[4];
        const uint32_t r = scan.ring(i);
        std::memcpy(b, &r, 4);
        data.append(b, 4);
      }
      if (scan.azimuth_size() == n) AppendFloat(&data, scan.azimuth(i));
    }
    cloud.set_data(std::move(data));
    (void)Put("/lidar", t, cloud);
  } else {
    (void)Put("/vehicle/frame", t, *tick.frame);
  }
  if (tick.perception != nullptr) {
    v1::PerceptionResult perception = *tick.perception;
    perception.clear_esdf();  // on /esdf
    (void)Put("/perception/result", t, perception);
  }
  if (tick.update != nullptr) {
    v1::UpdateRequest u = *tick.update;
    u.clear_perception();
    (void)Put("/localization/update", t, u);
  }
  if (tick.estimate != nullptr) (void)Put("/localization/estimate", t, *tick.estimate);
  v1::MissionStatus status = *tick.status;
  status.clear_estimate();
  (void)Put("/mission/status", t, status);

  // Foxglove's view of the same tick.
  if (tick.estimate != nullptr && tick.estimate->has_pose()) {
    PutPose2(tick.estimate->pose().pose(), time_s, "base_link", "/estimate/pose");
    foxglove::PointCloud particles;
    Stamp(time_s, particles.mutable_timestamp());
    particles.set_frame_id("map");
    SetPose(0, 0, 0, 0, particles.mutable_pose());
    particles.set_point_stride(16);
    Field(&particles, "x", 0);
    Field(&particles, "y", 4);
    Field(&particles, "z", 8);
    Field(&particles, "weight", 12);
    std::string data;
    for (const auto& p : tick.estimate->particles()) {
      AppendFloat(&data, static_cast<float>(p.x()));
      AppendFloat(&data, static_cast<float>(p.y()));
      AppendFloat(&data, 0.0f);
      AppendFloat(&data, static_cast<float>(p.weight()));
    }
    particles.set_data(std::move(data));
    (void)Put("/particles", t, particles);
  }
  if (tick.status->has_truth()) {
    PutPose2(tick.status->truth_pose(), time_s, "truth", "/truth/pose");
  }
  if (tick.perception != nullptr && tick.perception->has_esdf() && tick.perception->esdf().cols() > 0) {
    const v1::Grid2& g = tick.perception->esdf();
    foxglove::Grid grid;
    Stamp(time_s, grid.mutable_timestamp());
    grid.set_frame_id("base_link");
    SetPose(g.origin().x(), g.origin().y(), 0, g.origin().theta(), grid.mutable_pose());
    grid.set_column_count(g.cols());
    grid.mutable_cell_size()->set_x(g.resolution_m());
    grid.mutable_cell_size()->set_y(g.resolution_m());
    // Centimeters as int16 (±327 m): what a viewer needs, at half the bytes of float32 and far
    // better compressed.
    grid.set_row_stride(g.cols() * 2);
    grid.set_cell_stride(2);
    auto* f = grid.add_fields();
    f->set_name("esdf_cm");
    f->set_offset(0);
    f->set_type(foxglove::PackedElementField::INT16);
    // The cells as perception sent them (float or already quantized); a malformed grid is left out.
    const absl::StatusOr<std::vector<float>> cells = grid::Cells(g, uint64_t{1} << 24, "perception.esdf");
    std::string data;
    const std::vector<float> none;
    const std::vector<float>& values = cells.ok() ? *cells : none;
    data.reserve(values.size() * 2);
    for (float v : values) {
      const double cm = std::isfinite(v) ? std::clamp(std::round(v * 100.0), -32767.0, 32767.0) : 0.0;
      const int16_t q = static_cast<int16_t>(cm);
      char b[2];
      std::memcpy(b, &q, 2);
      data.append(b, 2);
    }
    grid.set_data(std::move(data));
    if (cells.ok()) (void)Put("/esdf", t, grid);
  }
  auto path = [&](const google::protobuf::RepeatedPtrField<v1::Point2>& points, const char* topic) {
    foxglove::PosesInFrame poses;
    Stamp(time_s, poses.mutable_timestamp());
    poses.set_frame_id("map");
    for (int i = 0; i < points.size(); ++i) {
      const auto& p = points[i];
      const auto& q = points[std::min(i + 1, points.size() - 1)];
      const double yaw = i + 1 < points.size() ? std::atan2(q.y() - p.y(), q.x() - p.x()) : 0.0;
      SetPose(p.x(), p.y(), 0, yaw, poses.add_poses());
    }
    (void)Put(topic, t, poses);
  };
  if (tick.status->route_size() > 0) {
    std::string route;
    for (const auto& p : tick.status->route()) route += p.SerializeAsString();
    if (route != last_route_) path(tick.status->route(), "/route");
    last_route_ = std::move(route);
  }
  if (tick.status->waypoints_size() > 0) path(tick.status->waypoints(), "/trajectory");
}

absl::Status DriveRecorder::Close() {
  {
    absl::MutexLock lock(&mu_);
    closed_ = true;  // the writer thread drains the queue, then ends
  }
  if (writer_thread_.joinable()) writer_thread_.join();
  if (writer_ == nullptr) return error_;
  absl::Status s = writer_->Close();  // a second Close answers the first one's status
  return error_.ok() ? s : error_;
}

}  // namespace altpilot::cli
