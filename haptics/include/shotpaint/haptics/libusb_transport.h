// The real USB transport over libusb-1.0, and the list of USB devices that
// Shotpaint knows (the Novint Falcon and the 3Dconnexion SpaceMouse family).
// libusb stays inside the .cpp: nothing here needs its header.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "shotpaint/haptics/usb_transport.h"

namespace shotpaint::haptics {

enum class DeviceKind { kNovintFalcon, kSpaceMouse };

// "Novint Falcon" or "3Dconnexion SpaceMouse".
std::string_view device_kind_name(DeviceKind kind);

// Which known device a vendor:product pair is: the Falcon 0403:cb48, a
// SpaceMouse 046d:c603-c62b or 256f:c62e-c63a (ranges inclusive); nullopt for
// anything else. Pure, tick-safe.
std::optional<DeviceKind> known_device_kind(std::uint16_t vendor, std::uint16_t product);

struct UsbDeviceInfo {
  std::uint16_t vendor = 0;
  std::uint16_t product = 0;
  std::uint8_t bus = 0;
  std::uint8_t address = 0;
  DeviceKind kind = DeviceKind::kNovintFalcon;
};

// "Novint Falcon (0403:cb48) on bus 1, address 7".
std::string describe_usb_device(const UsbDeviceInfo& device);

// The known devices on the USB bus, in bus order. Never throws: when libusb
// cannot start or enumerate (no USB in a container, no permission on the
// bus) it returns an empty list and, if `unavailable_reason` is given, sets
// it to a sentence the caller can show; it is cleared when listing worked.
std::vector<UsbDeviceInfo> list_known_devices(std::string* unavailable_reason = nullptr);

// One claimed interface of one USB device, reached through libusb. Each
// transport has its own libusb context, so transports on different threads
// never share libusb state. Not thread-safe: one thread drives one transport.
//
// Tick-safe (no allocation or locking in our code; libusb's Linux backend
// allocates its small URB records per transfer): read, write, control_out.
class LibusbTransport : public UsbTransport {
 public:
  // Timeout of control_out, which has no timeout parameter of its own.
  static constexpr int kControlTimeoutMs = 1000;

  // Opens the first device vendor:product on the bus and claims
  // `interface_number`. `in_endpoint` is the IN endpoint address (0x81, ...;
  // 0 picks the interface's first IN endpoint), `out_endpoint` the OUT one
  // (0: none, write() then throws). Bulk or interrupt is taken from the
  // endpoint descriptors. With `detach_kernel_driver` a kernel driver bound
  // to the interface (usbhid for the SpaceMouse) is detached, and reattached
  // by close(). Throws DeviceError saying which device (name and
  // vendor:product) and why: not plugged in, in use, no permission (a udev
  // rule is needed), or the libusb error's name.
  static std::unique_ptr<LibusbTransport> open(std::uint16_t vendor, std::uint16_t product,
                                               int interface_number, std::uint8_t in_endpoint,
                                               std::uint8_t out_endpoint,
                                               bool detach_kernel_driver);

  ~LibusbTransport() override;
  LibusbTransport(const LibusbTransport&) = delete;
  LibusbTransport& operator=(const LibusbTransport&) = delete;

  // Vendor request without data stage, host to device; waits up to
  // kControlTimeoutMs.
  void control_out(std::uint8_t request_type, std::uint8_t request, std::uint16_t value,
                   std::uint16_t index) override;
  // Bulk or interrupt OUT; a timeout_ms below 1 is taken as 1 (libusb reads 0
  // as "wait forever").
  void write(std::span<const std::uint8_t> bytes, int timeout_ms) override;
  // Bulk or interrupt IN. timeout_ms <= 0 polls without waiting: a transfer
  // stays queued between calls, so no byte is lost and a later read returns
  // it. An interrupt read returns one packet (one HID report) at most.
  std::size_t read(std::span<std::uint8_t> buffer, int timeout_ms) override;
  void close() noexcept override;

  // "Novint Falcon (0403:cb48)", as the error messages name the device.
  const std::string& device_label() const;

 private:
  struct Impl;
  explicit LibusbTransport(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace shotpaint::haptics
