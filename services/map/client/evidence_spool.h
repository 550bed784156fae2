#ifndef ALTPILOT_SERVICES_MAP_CLIENT_EVIDENCE_SPOOL_H_
#define ALTPILOT_SERVICES_MAP_CLIENT_EVIDENCE_SPOOL_H_

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "absl/status/statusor.h"
#include "altpilot/v1/map.grpc.pb.h"

// The car's outbox of landmark audit evidence (docs/landmark_audit.md): every batch is written to
// a spool directory before Enqueue returns, and a sender thread delivers the spool to the map
// service (MapService.ReportLandmarkEvidence) oldest first, deleting a file once the service has
// stored it. While the edge is unreachable the batches wait on disk (bounded: the oldest beyond
// max_batches are dropped, and counted); after a crash or restart the spool is read back and sent.
// A batch the service already has (a lost answer, retried) is a duplicate there and changes nothing.
namespace altpilot::map::client {

struct EvidenceSpoolOptions {
  std::string map_address;  // host:port of the map service
  std::string dir;          // created when missing
  size_t max_batches = 10000;
  int batches_per_request = 16;  // at most the service's limit (64)
  std::chrono::milliseconds deadline{5000};
  std::chrono::milliseconds retry_initial{200}, retry_max{10000};
};

class EvidenceSpool {
 public:
  // INVALID_ARGUMENT for bad options; the directory's error when it cannot be created or read.
  // Starts the sender.
  static absl::StatusOr<std::unique_ptr<EvidenceSpool>> Open(EvidenceSpoolOptions options);
  ~EvidenceSpool();  // stops the sender; what is unsent stays on disk

  // Durable when OK: the batch is in the spool (fsynced). The batch's key must be set.
  absl::Status Enqueue(const v1::EvidenceBatch& batch);
  size_t pending() const;
  uint64_t delivered() const { return delivered_; }
  uint64_t dropped() const { return dropped_; }
  // Waits until the spool is empty or `timeout` passes; true when empty.
  bool WaitUntilDelivered(std::chrono::milliseconds timeout);

 private:
  explicit EvidenceSpool(EvidenceSpoolOptions options) : options_(std::move(options)) {}
  void Run();
  // One request of the oldest batches; OK when the service stored (or already had) them.
  absl::Status SendSome();

  const EvidenceSpoolOptions options_;
  std::unique_ptr<v1::MapService::Stub> stub_;
  mutable std::mutex mu_;
  std::condition_variable cv_;
  std::deque<std::string> files_;  // spool file paths, oldest first
  uint64_t next_file_ = 0;
  bool stop_ = false;
  bool single_ = false;  // the last request was refused: send one batch per request to find the bad one
  std::atomic<uint64_t> delivered_{0}, dropped_{0};
  std::thread sender_;
};

}  // namespace altpilot::map::client

#endif  // ALTPILOT_SERVICES_MAP_CLIENT_EVIDENCE_SPOOL_H_
