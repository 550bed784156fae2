#include "services/map/client/evidence_spool.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "common/atomic_file.h"
#include "common/logging.h"
#include "common/rpc/client.h"
#include "common/rpc/status.h"

namespace altpilot::map::client {
namespace fs = std::filesystem;

absl::StatusOr<std::unique_ptr<EvidenceSpool>> EvidenceSpool::Open(EvidenceSpoolOptions options) {
  if (options.map_address.empty() || options.dir.empty()) {
    return absl::InvalidArgumentError("evidence spool: give the map service's address and a spool directory");
  }
  if (options.max_batches < 1 || options.batches_per_request < 1 || options.batches_per_request > 64) {
    return absl::InvalidArgumentError("evidence spool: max_batches ≥ 1, batches_per_request in [1, 64]");
  }
  std::error_code ec;
  fs::create_directories(options.dir, ec);
  if (ec) {
    return absl::PermissionDeniedError(
        absl::StrCat("cannot create spool directory '", options.dir, "': ", ec.message()));
  }
  std::unique_ptr<EvidenceSpool> spool(new EvidenceSpool(options));
  // What an earlier run left: the batch files, in the order they were written (names sort so).
  std::vector<std::string> found;
  for (const auto& entry : fs::directory_iterator(options.dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (entry.is_regular_file() && name.size() == 24 && name.rfind("batch-", 0) == 0 && name.ends_with(".pb")) {
      found.push_back(entry.path().string());
    }
  }
  if (ec) {
    return absl::PermissionDeniedError(absl::StrCat("cannot read spool directory '", options.dir, "': ", ec.message()));
  }
  std::sort(found.begin(), found.end());
  for (const std::string& f : found) spool->files_.push_back(f);
  if (!found.empty()) {
    const std::string last = fs::path(found.back()).filename().string();
    spool->next_file_ = std::stoull(last.substr(6, 15)) + 1;
  }
  spool->stub_ = v1::MapService::NewStub(rpc::MakeChannel(options.map_address));
  spool->sender_ = std::thread([s = spool.get()] { s->Run(); });
  return spool;
}

EvidenceSpool::~EvidenceSpool() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  cv_.notify_all();
  if (sender_.joinable()) sender_.join();
}

absl::Status EvidenceSpool::Enqueue(const v1::EvidenceBatch& batch) {
  if (batch.vehicle_id().empty() || batch.drive_id().empty()) {
    return absl::InvalidArgumentError("an evidence batch needs its vehicle_id and drive_id");
  }
  std::unique_lock<std::mutex> lock(mu_);
  const std::string path =
      (fs::path(options_.dir) / absl::StrFormat("batch-%015d.pb", static_cast<int64_t>(next_file_))).string();
  ++next_file_;
  if (auto s = WriteFileAtomically(path, batch.SerializeAsString()); !s.ok()) return s;
  files_.push_back(path);
  while (files_.size() > options_.max_batches) {
    std::error_code ec;
    fs::remove(files_.front(), ec);
    files_.pop_front();
    ++dropped_;
  }
  lock.unlock();
  cv_.notify_all();
  return absl::OkStatus();
}

size_t EvidenceSpool::pending() const {
  std::lock_guard<std::mutex> lock(mu_);
  return files_.size();
}

bool EvidenceSpool::WaitUntilDelivered(std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < until) {
    if (pending() == 0) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return pending() == 0;
}

absl::Status EvidenceSpool::SendSome() {
  std::vector<std::string> paths;
  {
    std::lock_guard<std::mutex> lock(mu_);
    const int per_request = single_ ? 1 : options_.batches_per_request;
    for (size_t i = 0; i < files_.size() && static_cast<int>(paths.size()) < per_request; ++i) {
      paths.push_back(files_[i]);
    }
  }
  v1::ReportLandmarkEvidenceRequest req;
  std::vector<std::string> unreadable;
  for (const std::string& p : paths) {
    std::error_code gone;
    if (!fs::exists(p, gone)) continue;  // dropped meanwhile (max_batches), and counted there
    std::ifstream in(p, std::ios::binary);
    std::stringstream bytes;
    bytes << in.rdbuf();
    if (!in || !req.add_batches()->ParseFromString(bytes.str())) {
      req.mutable_batches()->RemoveLast();
      unreadable.push_back(p);  // a torn or foreign file: it can never be sent
    }
  }
  absl::Status status = absl::OkStatus();
  if (req.batches_size() > 0) {
    grpc::ClientContext ctx;
    ctx.set_deadline(std::chrono::system_clock::now() + options_.deadline);
    v1::ReportLandmarkEvidenceResponse resp;
    status = rpc::FromGrpcStatus(stub_->ReportLandmarkEvidence(&ctx, req, &resp));
    if (!status.ok() && status.code() != absl::StatusCode::kInvalidArgument) return status;
    if (!status.ok() && req.batches_size() > 1) {
      // One batch the service refuses as invalid refuses its request: find it, one at a time.
      single_ = true;
      return absl::OkStatus();
    }
    // A batch the service refuses as invalid would block the spool forever: it is dropped.
    if (!status.ok()) {
      ALTPILOT_LOG(WARNING) << "evidence refused by the map service, dropped: " << status;
    } else {
      single_ = false;
    }
  }
  std::lock_guard<std::mutex> lock(mu_);
  for (const std::string& p : paths) {
    std::error_code ec;
    fs::remove(p, ec);
    if (!files_.empty() && files_.front() == p) files_.pop_front();
  }
  const bool refused = !status.ok();
  const uint64_t sent = refused ? 0 : static_cast<uint64_t>(req.batches_size());
  delivered_ += sent;
  dropped_ += (refused ? static_cast<uint64_t>(req.batches_size()) : 0) + unreadable.size();
  return absl::OkStatus();
}

void EvidenceSpool::Run() {
  std::chrono::milliseconds backoff = options_.retry_initial;
  std::unique_lock<std::mutex> lock(mu_);
  while (!stop_) {
    if (files_.empty()) {
      cv_.wait(lock, [this] { return stop_ || !files_.empty(); });
      continue;
    }
    lock.unlock();
    const absl::Status s = SendSome();
    lock.lock();
    if (s.ok()) {
      backoff = options_.retry_initial;
      continue;
    }
    // The edge is unreachable (or busy): wait, doubling up to retry_max, and try again.
    cv_.wait_for(lock, backoff, [this] { return stop_; });
    backoff = std::min(options_.retry_max, backoff * 2);
  }
}

}  // namespace altpilot::map::client
