// The OpenHaptics HD API's C types and values (hd.h, hdDefines.h,
// hdScheduler.h), declared here so that nothing of the vendor's SDK is needed
// to build. Shared by OpenHapticsDevice, which loads the runtime with dlopen,
// and the tests' stand-in runtime, which exports the same entry points.
//
// Each value was checked in two independent places: a copy of SensAble's
// headers (OpenHaptics 3.x) and third-party bindings of the same API
// (ManagedPhantom's C# wrapper; a Unity plugin's enum; H3D's PhantomDevice for
// units). One exception: the unit of HD_NOMINAL_MAX_DAMPING (N s/mm) was found
// in none of them; it is assumed from the API working in millimetres
// throughout. On Linux HDAPIENTRY and HDCALLBACK are empty: plain C calls.
#pragma once

namespace shotpaint::haptics::hd {

using HHD = unsigned int;
using HDenum = unsigned int;
using HDerror = unsigned int;
using HDint = int;
using HDdouble = double;
using HDushort = unsigned short;
using HDstring = const char*;
using HDCallbackCode = unsigned int;
using HDSchedulerHandle = unsigned long;
using HDSchedulerCallback = HDCallbackCode (*)(void*);
struct HDErrorInfo {
  HDerror errorCode;
  int internalErrorCode;
  HHD hHD;
};

// Error codes.
constexpr HDerror HD_SUCCESS = 0x0000;
constexpr HDerror HD_INVALID_ENUM = 0x0100;
constexpr HDerror HD_INVALID_OPERATION = 0x0102;
constexpr HDerror HD_DEVICE_ALREADY_INITIATED = 0x0301;
constexpr HDerror HD_TIMER_ERROR = 0x0304;
constexpr HDerror HD_ILLEGAL_BEGIN = 0x0400;
constexpr HDerror HD_SCHEDULER_FULL = 0x0501;

// Parameters and capabilities.
constexpr HDenum HD_CURRENT_BUTTONS = 0x2000;
constexpr HDenum HD_CURRENT_POSITION = 0x2050;  // 3 doubles, mm
constexpr HDenum HD_CURRENT_VELOCITY = 0x2051;  // 3 doubles, mm/s
constexpr HDenum HD_DEVICE_MODEL_TYPE = 0x2501;
constexpr HDenum HD_USABLE_WORKSPACE_DIMENSIONS = 0x2551;  // min x,y,z, max x,y,z, mm
constexpr HDenum HD_CALIBRATION_STYLE = 0x2555;
constexpr HDenum HD_NOMINAL_MAX_STIFFNESS = 0x2602;  // N/mm
constexpr HDenum HD_NOMINAL_MAX_FORCE = 0x2603;      // N
constexpr HDenum HD_NOMINAL_MAX_DAMPING = 0x2609;    // N s/mm (see above)
constexpr HDenum HD_CURRENT_FORCE = 0x2700;          // 3 doubles, N
constexpr HDenum HD_FORCE_OUTPUT = 0x4000;
constexpr HDenum HD_MAX_FORCE_CLAMPING = 0x4001;
constexpr HDenum HD_CALIBRATION_OK = 0x5000;
constexpr HDenum HD_CALIBRATION_NEEDS_UPDATE = 0x5001;
constexpr HDenum HD_CALIBRATION_AUTO = 1u << 1;
constexpr HDenum HD_CALIBRATION_INKWELL = 1u << 2;

// The scheduler.
constexpr HDCallbackCode HD_CALLBACK_DONE = 0;
constexpr HDCallbackCode HD_CALLBACK_CONTINUE = 1;
constexpr HDushort HD_MAX_SCHEDULER_PRIORITY = 0xFFFF;  // USHRT_MAX
constexpr HHD HD_INVALID_HANDLE = 0xFFFFFFFFu;

}  // namespace shotpaint::haptics::hd
