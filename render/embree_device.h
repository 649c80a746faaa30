// internal: the Embree device of one render() call (or kept across frames by render::Device), with
// its error and memory callbacks, and the floating-point mode Embree wants in every thread that
// builds or traces. Not part of the public API.
#pragma once

#include <embree3/rtcore.h>
#include <pmmintrin.h>
#include <xmmintrin.h>

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace thicket::render::detail {

// State shared with Embree's callbacks. The error callback may run on any build thread.
struct DeviceMonitor {
  std::mutex mutex;
  std::string first_error;
  std::atomic<int64_t> current_bytes{0};
  std::atomic<int64_t> peak_bytes{0};
};

// The first failure of a frame's work where nothing may throw (Embree's filter functions, the
// tiles' shading): recorded there, thrown by the next EmbreeContext::check, after the frame.
class FrameFailure {
 public:
  bool failed() const { return failed_.load(std::memory_order_relaxed); }
  // Keeps `failure` when it is the frame's first; cheap once one is kept.
  void record(std::exception_ptr failure) {
    if (failed()) return;
    std::lock_guard<std::mutex> lock(mutex_);
    if (!first_) first_ = std::move(failure);
    failed_.store(true);
  }
  void rethrow() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (first_) std::rethrow_exception(first_);
  }

 private:
  std::atomic<bool> failed_{false};
  std::mutex mutex_;
  std::exception_ptr first_;
};

// A device with its callbacks' state (render::Device holds one across frames).
struct DeviceState {
  DeviceMonitor monitor;
  RTCDevice device = nullptr;
  DeviceState();
  ~DeviceState();
  DeviceState(const DeviceState&) = delete;
  DeviceState& operator=(const DeviceState&) = delete;
};

// One frame's Embree state: the device (its own, or a render::Device's kept across frames) and
// the frame's scenes, released in the right order on every exit path.
class EmbreeContext {
 public:
  // shared: a device kept across frames (its peak is restarted at the frame's start), or null
  // for a device of this frame's own.
  explicit EmbreeContext(DeviceState* shared = nullptr);
  ~EmbreeContext();
  EmbreeContext(const EmbreeContext&) = delete;
  EmbreeContext& operator=(const EmbreeContext&) = delete;

  // Throws if any Embree call since the last check reported an error, or what failures()
  // recorded (as it was recorded: a TextureError stays one).
  void check(const std::string& what);
  FrameFailure& failures() { return failures_; }

  RTCDevice device() const { return state_->device; }
  RTCScene& scene() { return scene_; }
  std::vector<RTCScene>& prototypes() { return prototypes_; }  // null = unused prototype
  // The frame's peak: what the device held at the start (a shared device's leftovers) excluded.
  size_t peak_bytes() const {
    return static_cast<size_t>(std::max<int64_t>(0, state_->monitor.peak_bytes - start_bytes_));
  }

 private:
  std::unique_ptr<DeviceState> own_;
  DeviceState* state_ = nullptr;
  int64_t start_bytes_ = 0;
  RTCScene scene_ = nullptr;
  std::vector<RTCScene> prototypes_;
  FrameFailure failures_;
};

// Embree wants flush-to-zero and denormals-are-zero in every thread that traces or builds. The
// previous MXCSR is restored so TBB worker threads go back to other work unchanged.
class FlushDenormalsScope {
 public:
  FlushDenormalsScope() : saved_(_mm_getcsr()) {
    _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
    _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
  }
  ~FlushDenormalsScope() { _mm_setcsr(saved_); }
  FlushDenormalsScope(const FlushDenormalsScope&) = delete;
  FlushDenormalsScope& operator=(const FlushDenormalsScope&) = delete;

 private:
  unsigned int saved_;
};

}  // namespace thicket::render::detail
