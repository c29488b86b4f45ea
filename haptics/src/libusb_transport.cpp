#include "shotpaint/haptics/libusb_transport.h"

#include <libusb-1.0/libusb.h>

#include <algorithm>
#include <chrono>
#include <climits>
#include <cstdio>
#include <exception>
#include <utility>

#include "shotpaint/haptics/device.h"
#include "shotpaint/haptics/usb_ids.h"

namespace shotpaint::haptics {
namespace {

// Bulk reads of an FTDI chip come in 64-byte packets; a few kilobytes hold
// any read the device code asks for in one go.
constexpr std::size_t kReadCapacity = 4096;
constexpr const char* kNoBusVisible =
    "libusb sees no USB bus on this machine (in a container, pass /dev/bus/usb through)";
// How long close() waits for a cancelled read to come back before giving up.
constexpr int kCancelWaitMs = 200;

std::string hex(unsigned value, int digits) {
  char text[8];
  std::snprintf(text, sizeof text, "%0*x", digits, value);
  return text;
}

std::string vendor_product(std::uint16_t vendor, std::uint16_t product) {
  return hex(vendor, 4) + ":" + hex(product, 4);
}

std::string device_label_of(std::uint16_t vendor, std::uint16_t product) {
  if (const auto kind = known_device_kind(vendor, product)) {
    return std::string(device_kind_name(*kind)) + " (" + vendor_product(vendor, product) + ")";
  }
  return "USB device " + vendor_product(vendor, product);
}

// "LIBUSB_ERROR_IO (Input/Output Error)": the name to search for, and what it means.
std::string usb_error_text(int code) {
  return std::string(libusb_error_name(code)) + " (" + libusb_strerror(code) + ")";
}

std::string access_denied_message(const std::string& label, std::uint16_t vendor,
                                  std::uint16_t product) {
  return label + ": permission denied (LIBUSB_ERROR_ACCESS). A udev rule must give your user " +
         "access to USB device " + vendor_product(vendor, product) +
         ", e.g. a file /etc/udev/rules.d/70-shotpaint.rules holding the line "
         "SUBSYSTEM==\"usb\", " +
         "ATTRS{idVendor}==\"" + hex(vendor, 4) + "\", ATTRS{idProduct}==\"" + hex(product, 4) +
         "\", TAG+=\"uaccess\"; then run `sudo udevadm control --reload-rules` and plug the " +
         "device in again";
}

// Owns a libusb context (unless handed over) and one device list.
class DeviceListing {
 public:
  DeviceListing() = default;
  DeviceListing(const DeviceListing&) = delete;
  DeviceListing& operator=(const DeviceListing&) = delete;
  ~DeviceListing() {
    free_list();
    if (owns_context_) libusb_exit(context_);
  }
  // 0 or a libusb error code; `what` says which step failed.
  int start(const char*& what) {
    what = "libusb could not start";
    if (const int rc = libusb_init(&context_); rc != 0) return rc;
    owns_context_ = true;
    what = "libusb could not list the USB devices";
    const ssize_t count = libusb_get_device_list(context_, &list_);
    if (count < 0) {
      list_ = nullptr;
      return static_cast<int>(count);
    }
    count_ = static_cast<std::size_t>(count);
    return 0;
  }
  std::span<libusb_device*> devices() const { return {list_, count_}; }
  void free_list() {
    if (list_) libusb_free_device_list(list_, 1);
    list_ = nullptr;
    count_ = 0;
  }
  // Hands the context over; the list must be freed first (it belongs to it).
  libusb_context* release_context() {
    free_list();
    owns_context_ = false;
    return context_;
  }

 private:
  libusb_context* context_ = nullptr;
  bool owns_context_ = false;
  libusb_device** list_ = nullptr;
  std::size_t count_ = 0;
};

struct DeviceUnref {
  void operator()(libusb_device* device) const { libusb_unref_device(device); }
};

struct EndpointInfo {
  std::uint8_t address = 0;
  bool interrupt = false;
  int max_packet = 0;
};

// Endpoint `address` (or, for address 0, the first IN endpoint) of altsetting
// 0 of the interface; nullopt if absent or neither bulk nor interrupt.
std::optional<EndpointInfo> find_endpoint(const libusb_interface_descriptor& interface,
                                          std::uint8_t address, bool want_in) {
  for (int e = 0; e < interface.bNumEndpoints; ++e) {
    const libusb_endpoint_descriptor& endpoint = interface.endpoint[e];
    const bool is_in = (endpoint.bEndpointAddress & LIBUSB_ENDPOINT_IN) != 0;
    const int type = endpoint.bmAttributes & LIBUSB_TRANSFER_TYPE_MASK;
    if (type != LIBUSB_TRANSFER_TYPE_BULK && type != LIBUSB_TRANSFER_TYPE_INTERRUPT) continue;
    if (is_in != want_in) continue;
    if (address != 0 && endpoint.bEndpointAddress != address) continue;
    return EndpointInfo{endpoint.bEndpointAddress, type == LIBUSB_TRANSFER_TYPE_INTERRUPT,
                        endpoint.wMaxPacketSize & 0x7ff};
  }
  return std::nullopt;
}

}  // namespace

std::string_view device_kind_name(DeviceKind kind) {
  switch (kind) {
    case DeviceKind::kNovintFalcon:
      return "Novint Falcon";
    case DeviceKind::kSpaceMouse:
      return "3Dconnexion SpaceMouse";
  }
  return "USB device";
}

std::optional<DeviceKind> known_device_kind(std::uint16_t vendor, std::uint16_t product) {
  if (vendor == kFalconVendorId && product == kFalconProductId) return DeviceKind::kNovintFalcon;
  if (vendor == kLogitechVendorId && product >= kLogitechSpaceMouseFirst &&
      product <= kLogitechSpaceMouseLast) {
    return DeviceKind::kSpaceMouse;
  }
  if (vendor == k3DconnexionVendorId && product >= k3DconnexionSpaceMouseFirst &&
      product <= k3DconnexionSpaceMouseLast) {
    return DeviceKind::kSpaceMouse;
  }
  return std::nullopt;
}

std::string describe_usb_device(const UsbDeviceInfo& device) {
  return device_label_of(device.vendor, device.product) + " on bus " + std::to_string(device.bus) +
         ", address " + std::to_string(device.address);
}

std::vector<UsbDeviceInfo> list_known_devices(std::string* unavailable_reason) {
  std::vector<UsbDeviceInfo> found;
  std::string reason;
  try {
    DeviceListing listing;
    const char* what = "";
    if (const int rc = listing.start(what); rc != 0) {
      reason = std::string("USB is not available here: ") + what + ": " + usb_error_text(rc);
    } else if (listing.devices().empty()) {
      // Every real machine has at least its root hubs on the list.
      reason = kNoBusVisible;
    } else {
      for (libusb_device* device : listing.devices()) {
        libusb_device_descriptor descriptor;
        if (libusb_get_device_descriptor(device, &descriptor) != 0) continue;
        if (const auto kind = known_device_kind(descriptor.idVendor, descriptor.idProduct)) {
          found.push_back({descriptor.idVendor, descriptor.idProduct, libusb_get_bus_number(device),
                           libusb_get_device_address(device), *kind});
        }
      }
    }
  } catch (const std::exception& e) {
    found.clear();
    reason = std::string("listing USB devices failed: ") + e.what();
  }
  if (unavailable_reason) *unavailable_reason = reason;
  return found;
}

struct LibusbTransport::Impl {
  std::string label;
  libusb_context* context = nullptr;
  libusb_device_handle* handle = nullptr;
  int interface_number = 0;
  bool interface_claimed = false;
  bool reattach_kernel_driver = false;
  EndpointInfo in;
  EndpointInfo out;  // address 0: none

  // The one IN transfer, queued by read() and kept queued across timeouts so
  // that a late packet is never lost; `completed` is set by its callback.
  libusb_transfer* transfer = nullptr;
  std::vector<std::uint8_t> read_buffer;
  bool in_flight = false;
  int completed = 0;
  // Bytes of a finished transfer that did not fit the caller's buffer.
  std::size_t unread_begin = 0;
  std::size_t unread_end = 0;
  bool closed = false;

  [[noreturn]] void fail(int code, const std::string& doing) const {
    if (code == LIBUSB_ERROR_NO_DEVICE) throw DeviceError(label + " was unplugged");
    throw DeviceError(label + ": " + doing + " failed: " + usb_error_text(code));
  }

  void check_open() const {
    if (closed) throw DeviceError(label + " is closed");
  }

  static void LIBUSB_CALL on_read_done(libusb_transfer* done) {
    Impl* self = static_cast<Impl*>(done->user_data);
    self->in_flight = false;
    self->completed = 1;
  }

  void submit_read(std::size_t length) {
    if (in.interrupt) {
      // One packet per transfer: HID reports are not self-delimiting, so two
      // of them must never arrive glued together.
      length = std::min<std::size_t>(length, static_cast<std::size_t>(std::max(in.max_packet, 1)));
      libusb_fill_interrupt_transfer(transfer, handle, in.address, read_buffer.data(),
                                     static_cast<int>(length), &Impl::on_read_done, this, 0);
    } else {
      libusb_fill_bulk_transfer(transfer, handle, in.address, read_buffer.data(),
                                static_cast<int>(length), &Impl::on_read_done, this, 0);
    }
    completed = 0;
    if (const int rc = libusb_submit_transfer(transfer); rc != 0) {
      fail(rc, "reading endpoint 0x" + hex(in.address, 2));
    }
    in_flight = true;
  }

  // Runs libusb's event handling until the queued read finishes or
  // `timeout_ms` passes; timeout_ms <= 0 handles what is ready and returns.
  void wait_for_read(int timeout_ms) {
    using Clock = std::chrono::steady_clock;
    const Clock::time_point deadline = Clock::now() + std::chrono::milliseconds(timeout_ms);
    do {
      timeval wait{0, 0};
      if (timeout_ms > 0) {
        const auto left =
            std::chrono::duration_cast<std::chrono::microseconds>(deadline - Clock::now());
        if (left.count() <= 0) return;
        wait.tv_sec = static_cast<time_t>(left.count() / 1000000);
        wait.tv_usec = static_cast<suseconds_t>(left.count() % 1000000);
      }
      const int rc = libusb_handle_events_timeout_completed(context, &wait, &completed);
      if (rc != 0 && rc != LIBUSB_ERROR_INTERRUPTED && rc != LIBUSB_ERROR_TIMEOUT) {
        fail(rc, "waiting for endpoint 0x" + hex(in.address, 2));
      }
    } while (timeout_ms > 0 && !completed);
  }

  std::size_t hand_out(std::span<std::uint8_t> buffer) {
    const std::size_t n = std::min(buffer.size(), unread_end - unread_begin);
    std::copy_n(read_buffer.begin() + static_cast<std::ptrdiff_t>(unread_begin), n, buffer.begin());
    unread_begin += n;
    return n;
  }

  std::size_t finish_read(std::span<std::uint8_t> buffer) {
    completed = 0;
    switch (transfer->status) {
      case LIBUSB_TRANSFER_COMPLETED:
        unread_begin = 0;
        unread_end = static_cast<std::size_t>(transfer->actual_length);
        return hand_out(buffer);
      case LIBUSB_TRANSFER_TIMED_OUT:
      case LIBUSB_TRANSFER_CANCELLED:
        return 0;
      case LIBUSB_TRANSFER_NO_DEVICE:
        throw DeviceError(label + " was unplugged");
      case LIBUSB_TRANSFER_STALL:
        libusb_clear_halt(handle, in.address);
        throw DeviceError(label + ": endpoint 0x" + hex(in.address, 2) +
                          " stalled (the device refused the read)");
      case LIBUSB_TRANSFER_OVERFLOW:
        throw DeviceError(label + ": endpoint 0x" + hex(in.address, 2) +
                          " sent more than was asked for");
      case LIBUSB_TRANSFER_ERROR:
        break;
    }
    throw DeviceError(label + ": reading endpoint 0x" + hex(in.address, 2) +
                      " failed (was it unplugged?)");
  }

  void release() noexcept {
    if (transfer && in_flight) {
      libusb_cancel_transfer(transfer);
      const auto deadline =
          std::chrono::steady_clock::now() + std::chrono::milliseconds(kCancelWaitMs);
      while (in_flight && std::chrono::steady_clock::now() < deadline) {
        timeval wait{0, 10000};
        libusb_handle_events_timeout_completed(context, &wait, &completed);
      }
    }
    // A transfer libusb still owns must not be freed; leaking it is the lesser harm.
    if (transfer && !in_flight) libusb_free_transfer(transfer);
    transfer = nullptr;
    if (handle) {
      if (interface_claimed) libusb_release_interface(handle, interface_number);
      if (reattach_kernel_driver) libusb_attach_kernel_driver(handle, interface_number);
      libusb_close(handle);
    }
    interface_claimed = false;
    reattach_kernel_driver = false;
    handle = nullptr;
    if (context) libusb_exit(context);
    context = nullptr;
  }
};

LibusbTransport::LibusbTransport(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

LibusbTransport::~LibusbTransport() { close(); }

std::unique_ptr<LibusbTransport> LibusbTransport::open(std::uint16_t vendor, std::uint16_t product,
                                                       int interface_number,
                                                       std::uint8_t in_endpoint,
                                                       std::uint8_t out_endpoint,
                                                       bool detach_kernel_driver) {
  const std::string label = device_label_of(vendor, product);
  DeviceListing listing;
  const char* what = "";
  if (const int rc = listing.start(what); rc != 0) {
    throw DeviceError("cannot open " + label + ": " + what + ": " + usb_error_text(rc));
  }
  libusb_device* match = nullptr;
  for (libusb_device* device : listing.devices()) {
    libusb_device_descriptor descriptor;
    if (libusb_get_device_descriptor(device, &descriptor) != 0) continue;
    if (descriptor.idVendor == vendor && descriptor.idProduct == product) {
      match = libusb_ref_device(device);
      break;
    }
  }
  if (!match) {
    throw DeviceError("no " + label + " is plugged in" +
                      (listing.devices().empty() ? std::string("; ") + kNoBusVisible : ""));
  }

  // From here on the transport's destructor undoes whatever was set up; the
  // device reference is dropped before it (declared after), while the
  // context still lives.
  auto impl = std::make_unique<Impl>();
  impl->label = label;
  impl->context = listing.release_context();
  impl->interface_number = interface_number;
  std::unique_ptr<LibusbTransport> transport(new LibusbTransport(std::move(impl)));
  const std::unique_ptr<libusb_device, DeviceUnref> device_ref(match);
  Impl& self = *transport->impl_;

  if (const int rc = libusb_open(match, &self.handle); rc != 0) {
    self.handle = nullptr;
    if (rc == LIBUSB_ERROR_ACCESS) throw DeviceError(access_denied_message(label, vendor, product));
    if (rc == LIBUSB_ERROR_NO_DEVICE) throw DeviceError("no " + label + " is plugged in");
    if (rc == LIBUSB_ERROR_BUSY) {
      throw DeviceError(label + " is in use by another program (LIBUSB_ERROR_BUSY)");
    }
    self.fail(rc, "opening the device");
  }

  libusb_config_descriptor* config = nullptr;
  if (const int rc = libusb_get_active_config_descriptor(match, &config); rc != 0) {
    self.fail(rc, "reading the configuration descriptor");
  }
  const libusb_interface_descriptor* interface = nullptr;
  for (int i = 0; i < config->bNumInterfaces; ++i) {
    const libusb_interface& candidate = config->interface[i];
    if (candidate.num_altsetting > 0 &&
        candidate.altsetting[0].bInterfaceNumber == interface_number) {
      interface = &candidate.altsetting[0];
    }
  }
  std::optional<EndpointInfo> in, out;
  if (interface) {
    in = find_endpoint(*interface, in_endpoint, true);
    if (out_endpoint != 0) out = find_endpoint(*interface, out_endpoint, false);
  }
  libusb_free_config_descriptor(config);
  const std::string on_interface = " on interface " + std::to_string(interface_number);
  if (!interface)
    throw DeviceError(label + " has no interface " + std::to_string(interface_number));
  if (!in) {
    throw DeviceError(label + " has no " +
                      (in_endpoint ? "IN endpoint 0x" + hex(in_endpoint, 2) : "IN endpoint") +
                      on_interface);
  }
  if (out_endpoint != 0 && !out) {
    throw DeviceError(label + " has no OUT endpoint 0x" + hex(out_endpoint, 2) + on_interface);
  }
  self.in = *in;
  if (out) self.out = *out;

  if (detach_kernel_driver && libusb_kernel_driver_active(self.handle, interface_number) == 1) {
    const int rc = libusb_detach_kernel_driver(self.handle, interface_number);
    if (rc == 0) {
      self.reattach_kernel_driver = true;
    } else if (rc == LIBUSB_ERROR_ACCESS) {
      throw DeviceError(access_denied_message(label, vendor, product));
    } else if (rc != LIBUSB_ERROR_NOT_FOUND && rc != LIBUSB_ERROR_NOT_SUPPORTED) {
      self.fail(rc,
                "detaching the kernel driver from interface " + std::to_string(interface_number));
    }
  }
  if (const int rc = libusb_claim_interface(self.handle, interface_number); rc != 0) {
    if (rc == LIBUSB_ERROR_BUSY) {
      throw DeviceError(label + " is in use by another program" +
                        (detach_kernel_driver ? "" : " or a kernel driver") +
                        " (LIBUSB_ERROR_BUSY)");
    }
    if (rc == LIBUSB_ERROR_ACCESS) throw DeviceError(access_denied_message(label, vendor, product));
    self.fail(rc, "claiming interface " + std::to_string(interface_number));
  }
  self.interface_claimed = true;

  self.read_buffer.assign(kReadCapacity, 0);
  self.transfer = libusb_alloc_transfer(0);
  if (!self.transfer) throw DeviceError(label + ": libusb could not allocate a transfer");
  return transport;
}

void LibusbTransport::control_out(std::uint8_t request_type, std::uint8_t request,
                                  std::uint16_t value, std::uint16_t index) {
  impl_->check_open();
  const int rc = libusb_control_transfer(impl_->handle, request_type, request, value, index,
                                         nullptr, 0, kControlTimeoutMs);
  if (rc < 0) {
    impl_->fail(rc, "control request 0x" + hex(request, 2) + " (value 0x" + hex(value, 4) +
                        ", index " + std::to_string(index) + ")");
  }
}

void LibusbTransport::write(std::span<const std::uint8_t> bytes, int timeout_ms) {
  Impl& self = *impl_;
  self.check_open();
  if (self.out.address == 0) throw DeviceError(self.label + " has no OUT endpoint to write to");
  if (bytes.size() > static_cast<std::size_t>(INT_MAX)) {
    throw DeviceError(self.label + ": a write of " + std::to_string(bytes.size()) +
                      " bytes is too long for one transfer");
  }
  if (bytes.empty()) return;
  // libusb never writes through a const pointer; its API just lacks the const.
  auto* data = const_cast<std::uint8_t*>(bytes.data());
  const int length = static_cast<int>(bytes.size());
  const unsigned timeout = static_cast<unsigned>(std::max(timeout_ms, 1));
  int written = 0;
  const int rc = self.out.interrupt ? libusb_interrupt_transfer(self.handle, self.out.address, data,
                                                                length, &written, timeout)
                                    : libusb_bulk_transfer(self.handle, self.out.address, data,
                                                           length, &written, timeout);
  if (rc == LIBUSB_ERROR_TIMEOUT) {
    throw DeviceError(self.label + " took " + std::to_string(written) + " of " +
                      std::to_string(length) + " bytes within " + std::to_string(timeout) +
                      " ms (it stopped answering)");
  }
  if (rc != 0) self.fail(rc, "writing endpoint 0x" + hex(self.out.address, 2));
  if (written != length) {
    throw DeviceError(self.label + " took " + std::to_string(written) + " of " +
                      std::to_string(length) + " bytes");
  }
}

std::size_t LibusbTransport::read(std::span<std::uint8_t> buffer, int timeout_ms) {
  Impl& self = *impl_;
  self.check_open();
  if (buffer.empty()) return 0;
  if (self.unread_begin < self.unread_end) return self.hand_out(buffer);
  if (!self.in_flight && !self.completed) {
    self.submit_read(std::min(buffer.size(), self.read_buffer.size()));
  }
  if (!self.completed) self.wait_for_read(timeout_ms);
  if (!self.completed) return 0;
  return self.finish_read(buffer);
}

void LibusbTransport::close() noexcept {
  if (!impl_ || impl_->closed) return;
  impl_->closed = true;
  impl_->release();
}

const std::string& LibusbTransport::device_label() const { return impl_->label; }

}  // namespace shotpaint::haptics
