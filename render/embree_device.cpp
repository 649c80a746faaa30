// The Embree device and its callbacks (see embree_device.h).
#include "render/embree_device.h"

#include <stdexcept>

#include "render/device.h"

namespace thicket::render::detail {
namespace {

void on_embree_error(void* user, RTCError code, const char* message) {
  auto* monitor = static_cast<DeviceMonitor*>(user);
  std::lock_guard<std::mutex> lock(monitor->mutex);
  if (monitor->first_error.empty()) {
    monitor->first_error = "Embree error " + std::to_string(static_cast<int>(code)) + ": " +
                           (message ? message : "(no message)");
  }
}

bool on_embree_memory(void* user, ssize_t bytes, bool /*post*/) {
  auto* monitor = static_cast<DeviceMonitor*>(user);
  const int64_t now = monitor->current_bytes.fetch_add(bytes) + bytes;
  int64_t peak = monitor->peak_bytes.load();
  while (now > peak && !monitor->peak_bytes.compare_exchange_weak(peak, now)) {
  }
  return true;  // never refuse an allocation
}

}  // namespace

DeviceState::DeviceState() {
  device = rtcNewDevice("verbose=0");
  if (!device) {
    throw std::runtime_error("render: rtcNewDevice failed (Embree error " +
                             std::to_string(static_cast<int>(rtcGetDeviceError(nullptr))) + ")");
  }
  rtcSetDeviceErrorFunction(device, on_embree_error, &monitor);
  rtcSetDeviceMemoryMonitorFunction(device, on_embree_memory, &monitor);
}

DeviceState::~DeviceState() { rtcReleaseDevice(device); }

EmbreeContext::EmbreeContext(DeviceState* shared) {
  if (!shared) own_ = std::make_unique<DeviceState>();
  state_ = shared ? shared : own_.get();
  // A shared device: an error of an earlier frame was reported by that frame, and this frame's
  // peak starts from what the device holds now.
  std::lock_guard<std::mutex> lock(state_->monitor.mutex);
  state_->monitor.first_error.clear();
  start_bytes_ = state_->monitor.current_bytes.load();
  state_->monitor.peak_bytes = start_bytes_;
}

EmbreeContext::~EmbreeContext() {
  if (scene_) rtcReleaseScene(scene_);
  for (RTCScene s : prototypes_) {
    if (s) rtcReleaseScene(s);
  }
}

void EmbreeContext::check(const std::string& what) {
  {
    std::lock_guard<std::mutex> lock(state_->monitor.mutex);
    if (!state_->monitor.first_error.empty()) {
      throw std::runtime_error("render: " + what + ": " + state_->monitor.first_error);
    }
  }
  failures_.rethrow();
}

}  // namespace thicket::render::detail

namespace thicket::render {

Device::Device() : state_(std::make_unique<detail::DeviceState>()) {}
Device::~Device() = default;

}  // namespace thicket::render
