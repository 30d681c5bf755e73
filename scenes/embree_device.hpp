#pragma once
// An Embree device behind a small RAII handle (no Embree type in this header).
//
// Embree errors become exceptions: the device installs an error callback
// whose user pointer is this device's own state (no global); the callback
// only records the error, and the wrapper throws std::runtime_error after
// the Embree call has returned (never through Embree's frames).
#include <memory>
#include <string>

namespace rappids {

class EmbreeScene;

class EmbreeDevice {
 public:
  /// Default configuration: "threads=1". Embree's own (TBB) worker threads
  /// only build BVHs; our scenes are small (a forest's BVH builds in about a
  /// millisecond, see BM_BuildScene), and one builder thread keeps builds
  /// deterministic and leaves the cores to the render / episode threads,
  /// which are ours (OpenMP in DepthCamera, the batch runner). Ray queries
  /// always run on the calling thread.
  static constexpr const char* kDefaultConfig = "threads=1";

  /// Creates a device with an Embree configuration string (see Embree's
  /// rtcNewDevice, e.g. "threads=1,verbose=0"). Throws std::runtime_error
  /// naming the configuration and Embree's error if Embree rejects it.
  explicit EmbreeDevice(const std::string& config = kDefaultConfig);
  ~EmbreeDevice();
  EmbreeDevice(EmbreeDevice&&) noexcept;
  EmbreeDevice& operator=(EmbreeDevice&&) noexcept;
  EmbreeDevice(const EmbreeDevice&) = delete;
  EmbreeDevice& operator=(const EmbreeDevice&) = delete;

  const std::string& config() const;
  /// Embree's version number, e.g. 31305 for 3.13.5.
  long embree_version() const;
  /// Raw device property query: `rtc_device_property` is a value of Embree's
  /// RTCDeviceProperty enum (e.g. 0 = version). An invalid value makes Embree
  /// report an error, which this throws as std::runtime_error.
  long property(int rtc_device_property) const;

  /// Shared state (Embree handle, pending error); defined in
  /// scenes/embree_internal.hpp (internal to scenes/). Scenes keep it
  /// alive, so a scene may outlive its EmbreeDevice object.
  struct State;

 private:
  friend class EmbreeScene;
  std::shared_ptr<State> state_;
};

}  // namespace rappids
