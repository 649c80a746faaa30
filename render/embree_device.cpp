// The Embree device and its callbacks (see embree_device.h).
#include "render/embree_device.h"

#include <stdexcept>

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

EmbreeContext::EmbreeContext() {
  device_ = rtcNewDevice("verbose=0");
  if (!device_) {
    throw std::runtime_error("render: rtcNewDevice failed (Embree error " +
                             std::to_string(static_cast<int>(rtcGetDeviceError(nullptr))) + ")");
  }
  rtcSetDeviceErrorFunction(device_, on_embree_error, &monitor_);
  rtcSetDeviceMemoryMonitorFunction(device_, on_embree_memory, &monitor_);
}

EmbreeContext::~EmbreeContext() {
  if (scene_) rtcReleaseScene(scene_);
  for (RTCScene s : prototypes_) {
    if (s) rtcReleaseScene(s);
  }
  rtcReleaseDevice(device_);
}

void EmbreeContext::check(const std::string& what) {
  std::lock_guard<std::mutex> lock(monitor_.mutex);
  if (!monitor_.first_error.empty()) {
    throw std::runtime_error("render: " + what + ": " + monitor_.first_error);
  }
}

}  // namespace thicket::render::detail
