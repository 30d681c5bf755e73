// EmbreeDevice: the RTCDevice and its error callback, which turns Embree
// errors into exceptions (the state it records into is shared with the
// scenes through embree_internal.hpp).
#include "scenes/embree_device.hpp"

#include <memory>
#include <stdexcept>
#include <string>

#include "scenes/embree_internal.hpp"

namespace rappids {

namespace {

// Embree calls this on the thread where the error happened; it must not
// throw, so it only records.
void on_embree_error(void* user_ptr, RTCError code, const char* text) {
  static_cast<EmbreeDevice::State*>(user_ptr)->record(code, text);
}

const char* embree_error_name(RTCError e) {
  switch (e) {
    case RTC_ERROR_NONE: return "none";
    case RTC_ERROR_UNKNOWN: return "unknown";
    case RTC_ERROR_INVALID_ARGUMENT: return "invalid argument";
    case RTC_ERROR_INVALID_OPERATION: return "invalid operation";
    case RTC_ERROR_OUT_OF_MEMORY: return "out of memory";
    case RTC_ERROR_UNSUPPORTED_CPU: return "unsupported CPU";
    case RTC_ERROR_CANCELLED: return "cancelled";
  }
  return "?";
}

}  // namespace

EmbreeDevice::EmbreeDevice(const std::string& config) : state_(std::make_shared<State>()) {
  state_->config = config;
  rtcGetDeviceError(nullptr);  // clear this thread's stale creation error, if any
  state_->device = rtcNewDevice(config.c_str());
  // Creation errors are reported through the thread-local "null device" error
  // (no callback can be installed yet). Should Embree return a device and
  // still report an error, that is a failure too. (Embree 3.13 silently
  // ignores unknown option names; malformed values are errors.)
  const RTCError creation_error = rtcGetDeviceError(nullptr);
  if (state_->device == nullptr || creation_error != RTC_ERROR_NONE) {
    throw std::runtime_error("EmbreeDevice: Embree rejected the configuration \"" + config +
                             "\" (error: " + embree_error_name(creation_error) + ")");
  }
  rtcSetDeviceErrorFunction(state_->device, on_embree_error, state_.get());
}

EmbreeDevice::~EmbreeDevice() = default;
EmbreeDevice::EmbreeDevice(EmbreeDevice&&) noexcept = default;
EmbreeDevice& EmbreeDevice::operator=(EmbreeDevice&&) noexcept = default;

const std::string& EmbreeDevice::config() const { return state_->config; }

long EmbreeDevice::embree_version() const {
  const long v = static_cast<long>(rtcGetDeviceProperty(state_->device, RTC_DEVICE_PROPERTY_VERSION));
  state_->throw_if_error("rtcGetDeviceProperty");
  return v;
}

long EmbreeDevice::property(int rtc_device_property) const {
  const long v = static_cast<long>(
      rtcGetDeviceProperty(state_->device, static_cast<RTCDeviceProperty>(rtc_device_property)));
  state_->throw_if_error(("rtcGetDeviceProperty(" + std::to_string(rtc_device_property) + ")").c_str());
  return v;
}

}  // namespace rappids
