// The bytes a USB device logic sends and receives, behind an interface, so
// that the Falcon and SpaceMouse code runs unchanged over libusb and over a
// scripted mock or a recorded packet trace in the tests.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

namespace shotpaint::haptics {

class UsbTransport {
 public:
  virtual ~UsbTransport() = default;
  // A control transfer without data stage (e.g. an FTDI vendor request).
  // Throws DeviceError when the device refuses it or is gone.
  virtual void control_out(std::uint8_t request_type, std::uint8_t request, std::uint16_t value,
                           std::uint16_t index) = 0;
  // Writes every byte to the bulk/interrupt OUT endpoint within timeout_ms.
  // Throws DeviceError on timeout or when the device is gone.
  virtual void write(std::span<const std::uint8_t> bytes, int timeout_ms) = 0;
  // Reads what the IN endpoint delivers within timeout_ms, up to
  // buffer.size() bytes; returns how many (0 on timeout). Raw bytes: for an
  // FTDI chip each 64-byte packet starts with its 2 modem-status bytes.
  // Throws DeviceError when the device is gone.
  virtual std::size_t read(std::span<std::uint8_t> buffer, int timeout_ms) = 0;
  // Releases the interface and closes the device. Safe twice; never throws.
  virtual void close() noexcept = 0;
};

}  // namespace shotpaint::haptics
