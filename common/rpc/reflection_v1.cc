#include "common/rpc/reflection_v1.h"

#include <grpcpp/generic/generic_stub.h>
#include <grpcpp/support/client_callback.h>

#include "absl/strings/str_cat.h"
#include "absl/synchronization/mutex.h"

namespace altpilot::rpc {
namespace {

// Answers one call with a status and nothing else.
class Refusal : public grpc::ServerGenericBidiReactor {
 public:
  explicit Refusal(const grpc::Status& status) { Finish(status); }
  void OnDone() override { delete this; }
};

class Relay;

// The relay's call to the v1alpha service: each callback hands over to the caller's side.
class TargetCall : public grpc::ClientBidiReactor<grpc::ByteBuffer, grpc::ByteBuffer> {
 public:
  explicit TargetCall(Relay* relay) : relay_(relay) {}
  void OnReadDone(bool ok) override;
  void OnWriteDone(bool ok) override;
  void OnDone(const grpc::Status& status) override;

 private:
  Relay* relay_;
};

// One v1 stream: a message from the caller is written to the target, and only when that write is
// done is the next one read (and the same the other way), so each buffer has one user at a time.
// Both calls end before it is deleted.
class Relay : public grpc::ServerGenericBidiReactor {
 public:
  Relay(grpc::GenericCallbackServerContext* ctx, const std::shared_ptr<grpc::Channel>& channel)
      : stub_(channel), target_(this) {
    target_ctx_.set_deadline(ctx->deadline());
    stub_.PrepareBidiStreamingCall(&target_ctx_, ReflectionV1Relay::kTarget, grpc::StubOptions(), &target_);
    target_.StartRead(&from_target_);
    target_.StartCall();
    StartRead(&from_caller_);
  }

  // The caller's side.
  void OnReadDone(bool ok) override {
    {
      absl::MutexLock lock(&mu_);
      if (target_done_) return;  // its status is (or will be) the caller's
    }
    if (ok) {
      target_.StartWrite(&from_caller_);
    } else {
      target_.StartWritesDone();  // the caller has sent everything
    }
  }
  void OnWriteDone(bool ok) override {
    grpc::Status status;
    bool finish = false;
    {
      absl::MutexLock lock(&mu_);
      writing_ = false;
      finish = target_done_;
      status = target_status_;
    }
    if (finish) {
      FinishOnce(status);
    } else if (ok) {
      target_.StartRead(&from_target_);
    } else {
      target_ctx_.TryCancel();  // the caller is gone
    }
  }
  void OnCancel() override { target_ctx_.TryCancel(); }
  void OnDone() override { Release(); }

  // The target's side.
  void CallerMessageWritten(bool ok) {
    if (ok) StartRead(&from_caller_);  // else the target call ended: TargetDone finishes
  }
  void TargetMessage(bool ok) {
    if (!ok) return;  // the target finished: TargetDone follows
    {
      absl::MutexLock lock(&mu_);
      writing_ = true;
    }
    StartWrite(&from_target_);
  }
  void TargetDone(const grpc::Status& status) {
    bool finish = false;
    {
      absl::MutexLock lock(&mu_);
      target_done_ = true;
      target_status_ = status;
      finish = !writing_;  // else OnWriteDone finishes after the last message
    }
    if (finish) FinishOnce(status);
    Release();
  }

 private:
  void FinishOnce(const grpc::Status& status) {
    {
      absl::MutexLock lock(&mu_);
      if (finished_) return;
      finished_ = true;
    }
    Finish(status);
  }
  void Release() {
    if (refs_.fetch_sub(1) == 1) delete this;
  }

  grpc::GenericStub stub_;
  grpc::ClientContext target_ctx_;
  TargetCall target_;
  grpc::ByteBuffer from_caller_, from_target_;
  absl::Mutex mu_;
  bool writing_ ABSL_GUARDED_BY(mu_) = false;
  bool target_done_ ABSL_GUARDED_BY(mu_) = false;
  bool finished_ ABSL_GUARDED_BY(mu_) = false;
  grpc::Status target_status_ ABSL_GUARDED_BY(mu_);
  std::atomic<int> refs_{2};  // the caller's call and the target call
};

void TargetCall::OnReadDone(bool ok) { relay_->TargetMessage(ok); }
void TargetCall::OnWriteDone(bool ok) { relay_->CallerMessageWritten(ok); }
void TargetCall::OnDone(const grpc::Status& status) { relay_->TargetDone(status); }

}  // namespace

grpc::ServerGenericBidiReactor* ReflectionV1Relay::CreateReactor(grpc::GenericCallbackServerContext* ctx) {
  if (ctx->method() != kMethod) {
    return new Refusal(grpc::Status(grpc::StatusCode::UNIMPLEMENTED, absl::StrCat("unknown method ", ctx->method())));
  }
  std::shared_ptr<grpc::Channel> channel = std::atomic_load(&channel_);
  if (!channel) return new Refusal(grpc::Status(grpc::StatusCode::UNAVAILABLE, "the server is starting"));
  return new Relay(ctx, channel);
}

}  // namespace altpilot::rpc
