// A test double of OpenHaptics' libHD.so: the HDAPI functions the phantom
// plugin resolves, with a scripted stylus and a 1 kHz scheduler thread.
// Environment variables, read by hdInitDevice:
//   FAKE_HD_INIT_FAIL=1          hdInitDevice fails (HD_COMM_CONFIG_ERROR)
//   FAKE_HD_CALIBRATION=update   needs an update HDAPI can do itself (auto)
//   FAKE_HD_CALIBRATION=manual   needs the stylus in the inkwell
//   FAKE_HD_FAIL_AFTER_FRAMES=n  frame n fails with HD_COMM_ERROR
//   FAKE_HD_POSITION=x,y,z       stylus position, mm (default 12.5,40,-7)
//   FAKE_HD_VELOCITY=x,y,z       mm/s (default 0,0,0): position moves with it
//   FAKE_HD_BUTTONS=n            button bits (default 0)
// The stylus is turned 90 degrees about +Y. Tests query it through the
// fake_hd_* functions.
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <mutex>
#include <thread>
#include <vector>

namespace {

typedef unsigned int HHD;
typedef unsigned int HDenum;
typedef unsigned int HDerror;
typedef unsigned long HDSchedulerHandle;
typedef unsigned int HDCallbackCode;
typedef HDCallbackCode (*HDSchedulerCallback)(void*);

struct HDErrorInfo {
  HDerror errorCode;
  int internalErrorCode;
  HHD hHD;
};

constexpr HDerror kSuccess = 0, kCommError = 0x0302, kCommConfigError = 0x0303,
                  kIllegalBegin = 0x0400;
constexpr HHD kInvalid = 0xFFFFFFFFu;

struct Callback {
  HDSchedulerHandle id;
  HDSchedulerCallback fn;
  void* data;
  bool active;
};

struct Fake {
  std::mutex mu;  // everything below
  std::deque<HDErrorInfo> errors;
  std::vector<Callback> callbacks;
  HDSchedulerHandle next_id = 1;
  bool initialised = false;
  bool force_output = false;
  int calibration = 0;  // 0 ok, 1 needs update, 2 needs manual input
  bool calibration_updated = false;
  long fail_after = -1;
  double p0[3] = {12.5, 40, -7}, v[3] = {0, 0, 0};
  int buttons = 0;
  double force[3] = {0, 0, 0};
  long frames = 0;
  bool in_frame = false;
  std::chrono::steady_clock::time_point t0;
};

Fake& fake() {
  static Fake f;
  return f;
}

std::thread scheduler;
std::atomic<bool> scheduler_running{false};

void push_error(Fake& f, HDerror code, int internal) {
  f.errors.push_back(HDErrorInfo{code, internal, 0});
}

void read3(const char* name, double* out) {
  if (const char* s = std::getenv(name)) std::sscanf(s, "%lf,%lf,%lf", &out[0], &out[1], &out[2]);
}

void scheduler_loop() {
  auto next = std::chrono::steady_clock::now();
  while (scheduler_running.load()) {
    next += std::chrono::milliseconds(1);
    std::vector<Callback> now;
    {
      std::lock_guard<std::mutex> lock(fake().mu);
      for (const Callback& c : fake().callbacks)
        if (c.active) now.push_back(c);
    }
    for (const Callback& c : now) {
      if (c.fn(c.data) == 0) {  // HD_CALLBACK_DONE
        std::lock_guard<std::mutex> lock(fake().mu);
        for (Callback& k : fake().callbacks)
          if (k.id == c.id) k.active = false;
      }
    }
    std::this_thread::sleep_until(next);
  }
}

}  // namespace

extern "C" {

HHD hdInitDevice(const char* name) {
  Fake& f = fake();
  std::lock_guard<std::mutex> lock(f.mu);
  f.errors.clear();
  f.callbacks.clear();
  f.calibration_updated = false;
  f.force_output = false;
  f.frames = 0;
  f.force[0] = f.force[1] = f.force[2] = 0;
  const char* fail = std::getenv("FAKE_HD_INIT_FAIL");
  if (fail != nullptr && std::strcmp(fail, "1") == 0) {
    push_error(f, kCommConfigError, 42);
    return kInvalid;
  }
  (void)name;
  const char* cal = std::getenv("FAKE_HD_CALIBRATION");
  f.calibration = cal == nullptr ? 0 : std::strcmp(cal, "update") == 0 ? 1 : std::strcmp(cal, "manual") == 0 ? 2 : 0;
  const char* after = std::getenv("FAKE_HD_FAIL_AFTER_FRAMES");
  f.fail_after = after != nullptr ? std::atol(after) : -1;
  f.p0[0] = 12.5, f.p0[1] = 40, f.p0[2] = -7;
  f.v[0] = f.v[1] = f.v[2] = 0;
  read3("FAKE_HD_POSITION", f.p0);
  read3("FAKE_HD_VELOCITY", f.v);
  const char* b = std::getenv("FAKE_HD_BUTTONS");
  f.buttons = b != nullptr ? std::atoi(b) : 0;
  f.initialised = true;
  f.t0 = std::chrono::steady_clock::now();
  return 1;
}

void hdDisableDevice(HHD) {
  std::lock_guard<std::mutex> lock(fake().mu);
  fake().initialised = false;
}

void hdMakeCurrentDevice(HHD) {}

HDErrorInfo hdGetError(void) {
  Fake& f = fake();
  std::lock_guard<std::mutex> lock(f.mu);
  if (f.errors.empty()) return HDErrorInfo{kSuccess, 0, 0};
  HDErrorInfo e = f.errors.front();
  f.errors.pop_front();
  return e;
}

const char* hdGetErrorString(HDerror code) {
  switch (code) {
    case kSuccess: return "HD_SUCCESS";
    case kCommError: return "HD_COMM_ERROR";
    case kCommConfigError: return "HD_COMM_CONFIG_ERROR";
    case kIllegalBegin: return "HD_ILLEGAL_BEGIN";
    default: return "HD_UNKNOWN_ERROR";
  }
}

void hdEnable(HDenum cap) {
  std::lock_guard<std::mutex> lock(fake().mu);
  if (cap == 0x4000) fake().force_output = true;
}

void hdStartScheduler(void) {
  if (scheduler_running.exchange(true)) return;
  scheduler = std::thread(scheduler_loop);
}

void hdStopScheduler(void) {
  if (!scheduler_running.exchange(false)) return;
  scheduler.join();
}

HDSchedulerHandle hdScheduleAsynchronous(HDSchedulerCallback fn, void* data, unsigned short) {
  std::lock_guard<std::mutex> lock(fake().mu);
  Callback c{fake().next_id++, fn, data, true};
  fake().callbacks.push_back(c);
  return c.id;
}

void hdUnschedule(HDSchedulerHandle id) {
  std::lock_guard<std::mutex> lock(fake().mu);
  for (Callback& c : fake().callbacks)
    if (c.id == id) c.active = false;
}

void hdBeginFrame(HHD) {
  Fake& f = fake();
  std::lock_guard<std::mutex> lock(f.mu);
  if (f.in_frame) push_error(f, kIllegalBegin, 0);
  f.in_frame = true;
}

void hdEndFrame(HHD) {
  Fake& f = fake();
  std::lock_guard<std::mutex> lock(f.mu);
  f.in_frame = false;
  ++f.frames;
  if (f.fail_after >= 0 && f.frames == f.fail_after) push_error(f, kCommError, 7);
}

void hdGetDoublev(HDenum what, double* out) {
  Fake& f = fake();
  std::lock_guard<std::mutex> lock(f.mu);
  const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - f.t0).count();
  double p[3];
  for (int i = 0; i < 3; ++i) p[i] = f.p0[i] + f.v[i] * t;
  switch (what) {
    case 0x2050: std::memcpy(out, p, sizeof p); break;          // HD_CURRENT_POSITION, mm
    case 0x2051: std::memcpy(out, f.v, sizeof f.v); break;      // HD_CURRENT_VELOCITY, mm/s
    case 0x2052: {                                              // HD_CURRENT_TRANSFORM
      // 90 degrees about +Y, column-major: x -> -z, z -> x.
      const double m[16] = {0, 0, -1, 0, 0, 1, 0, 0, 1, 0, 0, 0, p[0], p[1], p[2], 1};
      std::memcpy(out, m, sizeof m);
      break;
    }
    case 0x2551: {  // HD_USABLE_WORKSPACE_DIMENSIONS, mm
      const double w[6] = {-80, -60, -35, 80, 60, 35};
      std::memcpy(out, w, sizeof w);
      break;
    }
    case 0x2603: out[0] = 3.3; break;                           // HD_NOMINAL_MAX_FORCE, N
    case 0x2700: std::memcpy(out, f.force, sizeof f.force); break;
    default: push_error(f, 0x0100, 0);                          // HD_INVALID_ENUM
  }
}

void hdGetIntegerv(HDenum what, int* out) {
  Fake& f = fake();
  std::lock_guard<std::mutex> lock(f.mu);
  switch (what) {
    case 0x2000: out[0] = f.buttons; break;        // HD_CURRENT_BUTTONS
    case 0x2555: out[0] = f.calibration == 2 ? 4 : 2; break;  // INKWELL or AUTO
    case 0x2600: out[0] = 1000; break;             // HD_UPDATE_RATE
    default: push_error(f, 0x0100, 0);
  }
}

void hdSetDoublev(HDenum what, const double* in) {
  Fake& f = fake();
  std::lock_guard<std::mutex> lock(f.mu);
  if (what == 0x2700) std::memcpy(f.force, in, sizeof f.force);
  else push_error(f, 0x0100, 0);
}

HDenum hdCheckCalibration(void) {
  std::lock_guard<std::mutex> lock(fake().mu);
  return fake().calibration == 0 ? 0x5000 : fake().calibration == 1 ? 0x5001 : 0x5002;
}

void hdUpdateCalibration(HDenum style) {
  std::lock_guard<std::mutex> lock(fake().mu);
  if (style == 2 && fake().calibration == 1) {
    fake().calibration = 0;
    fake().calibration_updated = true;
  }
}

// --- for the tests ---------------------------------------------------------
void fake_hd_last_force(double out[3]) {
  std::lock_guard<std::mutex> lock(fake().mu);
  std::memcpy(out, fake().force, sizeof fake().force);
}
long fake_hd_frames(void) {
  std::lock_guard<std::mutex> lock(fake().mu);
  return fake().frames;
}
int fake_hd_force_output(void) {
  std::lock_guard<std::mutex> lock(fake().mu);
  return fake().force_output ? 1 : 0;
}
int fake_hd_calibration_updated(void) {
  std::lock_guard<std::mutex> lock(fake().mu);
  return fake().calibration_updated ? 1 : 0;
}

}  // extern "C"
