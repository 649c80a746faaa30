// An Embree device kept across frames: one per process or per animation, so that a `--frames`
// run creates Embree's device (its thread pool, its allocators) once instead of once per frame.
#pragma once

#include <memory>

namespace thicket::render {

namespace detail {
struct DeviceState;
}

// Pass to render() for every frame of an animation. Each frame still builds its own scenes and
// releases them when it ends; RenderStats::embree_peak_bytes stays the frame's own peak. One
// render() at a time per Device (frames are rendered one after another); a Device may be
// destroyed only when no render() using it runs. Throws std::runtime_error if Embree cannot
// create a device.
class Device {
 public:
  Device();
  ~Device();
  Device(const Device&) = delete;
  Device& operator=(const Device&) = delete;
  detail::DeviceState& state() { return *state_; }

 private:
  std::unique_ptr<detail::DeviceState> state_;
};

}  // namespace thicket::render
