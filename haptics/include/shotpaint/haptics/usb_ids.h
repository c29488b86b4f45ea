// USB identities of the devices Shotpaint drives (FACTS.md), in one place
// for the device code and the bus listing.
#pragma once

#include <cstdint>

namespace shotpaint::haptics {

// The Novint Falcon's FTDI chip.
inline constexpr std::uint16_t kFalconVendorId = 0x0403;
inline constexpr std::uint16_t kFalconProductId = 0xCB48;
// 3Dconnexion SpaceMice, under Logitech's vendor id and then their own.
inline constexpr std::uint16_t kLogitechVendorId = 0x046d;
inline constexpr std::uint16_t kLogitechSpaceMouseFirst = 0xc603;
inline constexpr std::uint16_t kLogitechSpaceMouseLast = 0xc62b;
inline constexpr std::uint16_t k3DconnexionVendorId = 0x256f;
inline constexpr std::uint16_t k3DconnexionSpaceMouseFirst = 0xc62e;
inline constexpr std::uint16_t k3DconnexionSpaceMouseLast = 0xc63a;

}  // namespace shotpaint::haptics
