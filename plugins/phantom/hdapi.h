// The few OpenHaptics HDAPI types, constants and functions the phantom
// plugin uses, declared here so it builds without the SDK. Values are those
// of the public OpenHaptics 3.x headers (hdDefines.h, hdScheduler.h,
// hdDevice.h); functions are resolved by name from libHD.so at run time.
#pragma once

#include <string>

namespace tofu_hd {

// hdDefines.h
typedef unsigned int HDuint;
typedef unsigned char HDboolean;
typedef unsigned long HDulong;
typedef unsigned short HDushort;
typedef int HDint;
typedef double HDdouble;
typedef unsigned int HDerror;
typedef unsigned int HDenum;
typedef const char* HDstring;
typedef unsigned int HHD;

struct HDErrorInfo {
  HDerror errorCode;      // HD_* error code
  int internalErrorCode;  // the device's own code
  HHD hHD;                // the device current when it happened
};

constexpr HDerror HD_SUCCESS = 0x0000;
constexpr HDerror HD_DEVICE_FAULT = 0x0300;
constexpr HDerror HD_COMM_ERROR = 0x0302;
constexpr HDerror HD_COMM_CONFIG_ERROR = 0x0303;

constexpr HDenum HD_CURRENT_BUTTONS = 0x2000;
constexpr HDenum HD_CURRENT_POSITION = 0x2050;   // 3 doubles, mm
constexpr HDenum HD_CURRENT_VELOCITY = 0x2051;   // 3 doubles, mm/s
constexpr HDenum HD_CURRENT_TRANSFORM = 0x2052;  // 16 doubles, column-major, mm
constexpr HDenum HD_USABLE_WORKSPACE_DIMENSIONS = 0x2551;  // 6 doubles, mm: min xyz, max xyz
constexpr HDenum HD_CALIBRATION_STYLE = 0x2555;
constexpr HDenum HD_UPDATE_RATE = 0x2600;        // int, Hz
constexpr HDenum HD_NOMINAL_MAX_FORCE = 0x2603;  // double, N
constexpr HDenum HD_CURRENT_FORCE = 0x2700;      // 3 doubles, N (HDAPI forces are SI)

constexpr HDenum HD_FORCE_OUTPUT = 0x4000;

constexpr HDenum HD_CALIBRATION_OK = 0x5000;
constexpr HDenum HD_CALIBRATION_NEEDS_UPDATE = 0x5001;
constexpr HDenum HD_CALIBRATION_NEEDS_MANUAL_INPUT = 0x5002;
constexpr HDenum HD_CALIBRATION_ENCODER_RESET = 1u << 0;
constexpr HDenum HD_CALIBRATION_AUTO = 1u << 1;
constexpr HDenum HD_CALIBRATION_INKWELL = 1u << 2;

constexpr HHD HD_INVALID_HANDLE = 0xFFFFFFFFu;
constexpr HDushort HD_MAX_SCHEDULER_PRIORITY = 0xFFFF;
constexpr HDushort HD_DEFAULT_SCHEDULER_PRIORITY = 0x7FFF;  // (max + min) / 2

// hdScheduler.h
typedef unsigned long HDSchedulerHandle;
typedef unsigned int HDCallbackCode;
typedef HDCallbackCode (*HDSchedulerCallback)(void* user_data);
constexpr HDCallbackCode HD_CALLBACK_DONE = 0;
constexpr HDCallbackCode HD_CALLBACK_CONTINUE = 1;

// The functions, resolved from libHD.so.
struct Api {
  void* library = nullptr;
  HHD (*hdInitDevice)(HDstring name) = nullptr;
  void (*hdDisableDevice)(HHD) = nullptr;
  void (*hdMakeCurrentDevice)(HHD) = nullptr;
  HDErrorInfo (*hdGetError)() = nullptr;
  HDstring (*hdGetErrorString)(HDerror) = nullptr;
  void (*hdEnable)(HDenum) = nullptr;
  void (*hdStartScheduler)() = nullptr;
  void (*hdStopScheduler)() = nullptr;
  HDSchedulerHandle (*hdScheduleAsynchronous)(HDSchedulerCallback, void*, HDushort) = nullptr;
  void (*hdUnschedule)(HDSchedulerHandle) = nullptr;
  void (*hdBeginFrame)(HHD) = nullptr;
  void (*hdEndFrame)(HHD) = nullptr;
  void (*hdGetDoublev)(HDenum, HDdouble*) = nullptr;
  void (*hdGetIntegerv)(HDenum, HDint*) = nullptr;
  void (*hdSetDoublev)(HDenum, const HDdouble*) = nullptr;
  HDenum (*hdCheckCalibration)() = nullptr;
  void (*hdUpdateCalibration)(HDenum) = nullptr;  // optional

  // dlopen(path, or "libHD.so" along the normal search) and resolve every
  // function. On failure returns false with the reason in *error and leaves
  // nothing loaded.
  bool load(const std::string& path, std::string* error);
  void unload();

  // "HD_COMM_ERROR (0x0302, device code 5)" for the oldest pending error,
  // or "" if none; pops it.
  std::string take_error();
};

}  // namespace tofu_hd
