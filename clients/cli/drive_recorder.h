#ifndef ALTPILOT_CLIENTS_CLI_DRIVE_RECORDER_H_
#define ALTPILOT_CLIENTS_CLI_DRIVE_RECORDER_H_

#include <deque>
#include <map>
#include <optional>
#include <thread>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/synchronization/mutex.h"
#include "altpilot/v1/map.pb.h"
#include "common/mcap/mcap.h"
#include "services/pilot/server/pilot.h"

// A drive as an MCAP file (`altpilot drive|demo --record FILE.mcap`), protobuf-encoded.
//
// For Foxglove (its well-known schemas, rendered without plugins; frames "map" and "base_link"):
//   /tf                  foxglove.FrameTransform   map → base_link (the estimate), map → truth
//   /lidar               foxglove.PointCloud       the scan in base_link (x, y, z, intensity, ring,
//                                                  azimuth: the only copy of the scan's points)
//   /esdf                foxglove.Grid             perception's ESDF in base_link (int16 cm, + on road)
//   /particles           foxglove.PointCloud       the estimate's particle subsample in map (x, y, z, weight)
//   /estimate/pose, /truth/pose   foxglove.PoseInFrame in map
//   /route, /trajectory  foxglove.PosesInFrame     the planned route and the next waypoints, in map
// The project's own messages (altpilot.v1), as they crossed the wire, for replay and inspection:
//   /vehicle/frame (SensorFrame: camera features, odometry, the scan's extrinsics; its points are
//   on /lidar, written right after it), /perception/result (its ESDF on /esdf),
//   /localization/initialize (InitializeRequest), /localization/update (UpdateRequest without its
//   perception), /localization/estimate (PoseEstimate), /mission/status (MissionStatus without its
//   estimate: state, command, per-stage latency, route, truth), /map/landmarks (the map service's
//   landmarks at the start).
// Attachment "given_map.osm": the car's map. Metadata "altpilot.drive": the drive's settings
// (map, method, seed, the localization overrides). Log times: simulation time.
namespace altpilot::cli {

struct RecordingInfo {
  std::string given_map_path;                   // attached
  std::map<std::string, std::string> settings;  // the "altpilot.drive" metadata
  v1::ListLandmarksResponse landmarks;
};

class DriveRecorder {
 public:
  static absl::StatusOr<std::unique_ptr<DriveRecorder>> Open(const std::string& path, const RecordingInfo& info);
  ~DriveRecorder();  // closes, ignoring errors, if Close was not called
  DriveRecorder(const DriveRecorder&) = delete;
  DriveRecorder& operator=(const DriveRecorder&) = delete;

  // One tick (the pilot's TickObserver, on the mission thread): copied into a queue that a writer
  // thread of the recorder serializes, compresses and writes, so a recording never delays the
  // car's tick. A tick that finds kMaxQueuedTicks waiting is dropped and counted (the disk is too
  // slow); write errors are kept and returned by Close (a full disk must not stop the car); ticks
  // after Close are dropped. Thread-safe.
  void OnTick(const pilot::server::TickRecord& tick);
  // Writes what is queued and closes the file: the first write error, if any.
  absl::Status Close();
  uint64_t messages();  // written, once closed (0 before)
  uint64_t dropped_ticks();
  static constexpr size_t kMaxQueuedTicks = 64;

 private:
  // A tick's messages, owned (a TickRecord only points at the pilot's).
  struct Tick {
    std::optional<v1::InitializeRequest> initialize;
    v1::SensorFrame frame;
    std::optional<v1::PerceptionResult> perception;
    std::optional<v1::UpdateRequest> update;
    std::optional<v1::PoseEstimate> estimate;
    v1::MissionStatus status;
  };

  DriveRecorder() = default;
  absl::Status Channel(const std::string& topic, const google::protobuf::Descriptor* type);
  absl::Status Put(const std::string& topic, uint64_t time_ns, const google::protobuf::Message& message);
  void WriteLoop();  // the writer thread
  void Record(const Tick& tick);
  // A map-frame pose as a /tf transform map → `frame` and a PoseInFrame on `topic`.
  void PutPose2(const v1::Pose2& pose, double time_s, const char* frame, const char* topic);

  absl::Mutex mu_;
  bool closed_ ABSL_GUARDED_BY(mu_) = false;
  std::deque<Tick> queue_ ABSL_GUARDED_BY(mu_);
  uint64_t dropped_ ABSL_GUARDED_BY(mu_) = 0;
  std::thread writer_thread_;

  // The writer thread's (and Open's / Close's once it has ended).
  std::unique_ptr<mcap::Writer> writer_;
  std::map<std::string, uint16_t> schemas_;   // full message name → schema id
  std::map<std::string, uint16_t> channels_;  // topic → channel id
  absl::Status error_;
  bool wrote_landmarks_ = false;
  std::string last_route_;  // the route is written when it changes
  v1::ListLandmarksResponse landmarks_;
};

// A serialized google.protobuf.FileDescriptorSet with `type`'s file and everything it imports
// (dependencies first): the schema data of an MCAP protobuf channel.
std::string FileDescriptorSetOf(const google::protobuf::Descriptor* type);

}  // namespace altpilot::cli

#endif  // ALTPILOT_CLIENTS_CLI_DRIVE_RECORDER_H_
