#ifndef ALTPILOT_COMMON_RPC_LATEST_VALUE_WRITER_H_
#define ALTPILOT_COMMON_RPC_LATEST_VALUE_WRITER_H_

#include <functional>
#include <optional>
#include <utility>

#include <grpcpp/support/server_callback.h>

#include "absl/synchronization/mutex.h"

namespace altpilot::rpc {

// A server stream of the latest value of something that changes (an estimate, a mission status):
// a slow client only ever has the newest value pending, never a backlog (a display wants the
// current belief). `subscribe(offer, end)` registers the reactor's callbacks with the source and
// returns a token (the source may call offer/end from inside subscribe, or from any thread
// afterwards); `unsubscribe(token)` runs in OnDone. Finish is held back until subscribe has
// returned, so OnDone always knows the token. `before_write` (optional) shapes each value when it
// is actually written, one at a time (a per-stream view that must know what this client was sent,
// not what was offered and then superseded). Deletes itself in OnDone.
template <typename T>
class LatestValueWriter : public grpc::ServerWriteReactor<T> {
 public:
  using Offer = std::function<void(const T&)>;
  using End = std::function<void(const grpc::Status&)>;

  LatestValueWriter(const std::function<int(Offer, End)>& subscribe, std::function<void(int)> unsubscribe,
                    std::function<void(T*)> before_write = nullptr)
      : unsubscribe_(std::move(unsubscribe)), before_write_(std::move(before_write)) {
    const int token = subscribe([this](const T& v) { OfferValue(v); }, [this](const grpc::Status& s) { EndWith(s); });
    absl::MutexLock lock(&mu_);
    token_ = token;
    constructed_ = true;
    if (deferred_) FinishLocked(*deferred_);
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
  void OnCancel() override { EndWith(grpc::Status::CANCELLED); }
  void OnDone() override {
    int token;
    {
      absl::MutexLock lock(&mu_);
      token = token_;
    }
    if (token != 0) unsubscribe_(token);
    delete this;
  }

 private:
  void OfferValue(const T& v) {
    absl::MutexLock lock(&mu_);
    if (finished_) return;
    pending_ = v;
    WriteNextLocked();
  }
  void EndWith(const grpc::Status& status) {
    absl::MutexLock lock(&mu_);
    if (!end_) end_ = status;
    if (!writing_ && !pending_) FinishLocked(*end_);
  }
  void WriteNextLocked() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) {
    if (writing_ || finished_) return;
    if (!pending_) {
      if (end_) FinishLocked(*end_);
      return;
    }
    current_ = std::move(*pending_);
    pending_.reset();
    if (before_write_) before_write_(&current_);
    writing_ = true;
    this->StartWrite(&current_);
  }
  void FinishLocked(const grpc::Status& status) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) {
    if (finished_) return;
    if (!constructed_) {
      if (!deferred_) deferred_ = status;
      return;
    }
    finished_ = true;
    this->Finish(status);
  }

  std::function<void(int)> unsubscribe_;
  std::function<void(T*)> before_write_;
  absl::Mutex mu_;
  int token_ ABSL_GUARDED_BY(mu_) = 0;
  bool constructed_ ABSL_GUARDED_BY(mu_) = false;
  bool writing_ ABSL_GUARDED_BY(mu_) = false;
  bool finished_ ABSL_GUARDED_BY(mu_) = false;
  std::optional<grpc::Status> deferred_ ABSL_GUARDED_BY(mu_);
  std::optional<grpc::Status> end_ ABSL_GUARDED_BY(mu_);
  std::optional<T> pending_ ABSL_GUARDED_BY(mu_);
  T current_ ABSL_GUARDED_BY(mu_);
};

}  // namespace altpilot::rpc

#endif  // ALTPILOT_COMMON_RPC_LATEST_VALUE_WRITER_H_
