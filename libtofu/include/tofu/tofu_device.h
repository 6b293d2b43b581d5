/*
 * libtofu devices, host side: open a device plugin, read the tool's pose,
 * send forces with safety checks, and the real-time runner that drives one
 * world and one device on a servo thread. See docs/devices.md.
 *
 * Finding a plugin: tofu_device_open("simulated", ...) looks for the file
 * libtofu_device_simulated.so in the plugin folder beside the loaded
 * libtofu (<libdir>/tofu/plugins, found at run time: any install prefix
 * works), then in the build tree's plugins/ when this libtofu is that
 * build's, then in each absolute directory of the colon-separated
 * TOFU_PLUGIN_PATH. Empty and relative entries, and entries that resolve
 * (realpath) to the working directory, are ignored: the current directory
 * is never searched. A name containing '/' is a path and is opened as
 * given. A plugin file, or a directory on its path (as given and
 * resolved), that is writable by group or others or owned by someone other
 * than the user or root is refused.
 *
 * Safety, whatever the plugin does:
 *  - a force with a NaN or infinite component is never passed on: zero force
 *    is sent instead and the call returns TOFU_E_INVALID_ARGUMENT;
 *  - every force is clamped to the device's max_force (norm, direction
 *    kept) and the clamp is counted;
 *  - the change of force between two writes is limited: a ramp, on at open,
 *    of max_force / (0.020 s * nominal_rate) per write (full scale in 20 ms,
 *    20 writes at 1 kHz; tofu_device_set_force_rate_limit changes or, with
 *    0, removes it); a device reporting a nominal_rate outside [1 Hz,
 *    100 kHz] (0: none, 1 kHz) is refused at open, and a runner bounds the
 *    ramp by its period. The clamp applies after it; a non-finite force still
 *    sends zero at once (the last force is no longer to be trusted);
 *  - quaternions are normalised without overflow (scaled first);
 *  - a state with a non-finite or zero-length pose is rejected: the last
 *    good state is returned instead with TOFU_E_DEVICE, and counted.
 */
#ifndef TOFU_TOFU_DEVICE_H
#define TOFU_TOFU_DEVICE_H

#include <stddef.h>
#include <stdint.h>

#include "tofu.h"
#include "tofu_plugin.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ------------------------------------------------------------------ device */

typedef struct tofu_device tofu_device;

/* Opens a plugin and creates its device from config_json (a JSON object;
   NULL means "{}"). Fails with TOFU_E_PLUGIN (file missing, no entry
   symbol, wrong ABI, table too small, unsafe file permissions) or
   TOFU_E_PARSE (not JSON, or a key the plugin does not know), or whatever
   the plugin's create returned; tofu_last_error() says why. */
TOFU_API tofu_status tofu_device_open(const char* name_or_path, const char* config_json,
                                      tofu_device** out);
/* Stops the device if started, destroys it and unloads the plugin. NULL is ignored. */
TOFU_API void tofu_device_close(tofu_device* device);
TOFU_API tofu_status tofu_device_start(tofu_device* device);
/* Sends zero force, then stops. Stopping a stopped device is OK. */
TOFU_API tofu_status tofu_device_stop(tofu_device* device);
/* The latest sample (TOFU_E_STATE before start). On TOFU_E_DEVICE *out still
   holds the last good sample (or the origin, identity, if none yet). */
TOFU_API tofu_status tofu_device_read_state(tofu_device* device, tofu_device_state* out);
/* Force to render, N, world frame, after the safety rules above. */
TOFU_API tofu_status tofu_device_write_force(tofu_device* device, const double force[3]);
/* Limit on |F_k - F_{k-1}| per write, N. At open: max_force / (0.020 s *
   nominal_rate), full scale in 20 ms (nominal_rate 1 kHz if the device gives
   none). 0 removes the limit. */
TOFU_API tofu_status tofu_device_set_force_rate_limit(tofu_device* device, double max_step);
TOFU_API tofu_status tofu_device_get_info(const tofu_device* device, tofu_device_info* out);
/* The plugin's name and description (owned by the device). */
TOFU_API const char* tofu_device_name(const tofu_device* device);
TOFU_API const char* tofu_device_description(const tofu_device* device);

typedef struct tofu_device_stats {
  uint32_t struct_size;
  uint64_t reads;              /* read_state calls that returned a sample  */
  uint64_t writes;             /* write_force calls                         */
  uint64_t clamped_forces;     /* forces cut down to max_force              */
  uint64_t rate_limited_forces;/* forces cut by the rate limit              */
  uint64_t nonfinite_forces;   /* forces replaced by zero                   */
  uint64_t rejected_poses;     /* samples with a non-finite pose            */
  uint64_t device_errors;      /* plugin callbacks that failed              */
  double last_force_sent[3];   /* N, what the plugin last received          */
} tofu_device_stats;

/* Counters since open; safe to call from any thread at any time. */
TOFU_API tofu_status tofu_device_get_stats(const tofu_device* device, tofu_device_stats* out);

/* One plugin file found by tofu_device_list. */
typedef struct tofu_device_plugin_desc {
  uint32_t struct_size;
  char name[64];          /* what to pass to tofu_device_open             */
  char description[256];
  char path[1024];        /* the file                                      */
  uint32_t abi_version;
} tofu_device_plugin_desc;

/* Enumerates the loadable plugins along the search path (the first file of
   each name wins, as in tofu_device_open; unloadable files are skipped).
   Writes up to capacity entries into out (may be NULL when capacity is 0)
   and sets *count to the number found. */
TOFU_API tofu_status tofu_device_list(tofu_device_plugin_desc* out, size_t capacity,
                                      size_t* count);

/* ------------------------------------------------------------------ runner */

/*
 * The runner: a servo thread that, every period (tau of the world by
 * default), reads the device, sets the tool's target pose, ticks the world
 * once and writes the filtered reaction force (eq 7, report.
 * tool_force_filtered: the force the object exerts on the tool, which is
 * what the hand should feel) to the device.
 *
 * Timing: absolute deadlines on CLOCK_MONOTONIC (clock_nanosleep
 * TIMER_ABSTIME), so the rate does not drift. Overrun policy: when a tick
 * ends after the next deadline, the missed deadlines are skipped, not made
 * up: the next tick runs at the first deadline still in the future (on the
 * same grid), the overrun is counted, and the world then advances one tick
 * per served period. Never several ticks in a burst, which would jolt the
 * device; the simulation falls behind the wall clock instead.
 *
 * While a runner runs, its world and device belong to the servo thread: the
 * host must not call them; it reads the state through tofu_runner_snapshot.
 * The world and the device must outlive the runner. Create, start, stop and
 * destroy a runner from one thread; snapshots and stats from any.
 * A world whose tick takes longer than the period is served at a fraction
 * of the rate (an overrun every tick), never faster than one tick a period.
 */
typedef struct tofu_runner tofu_runner;

typedef struct tofu_runner_def {
  uint32_t struct_size;
  double period;          /* s; 0 (default): the world's time_step        */
  int realtime_priority;  /* SCHED_FIFO priority to try (default 80; 0:
                             don't); silently falls back to normal         */
  double force_scale;     /* multiplies the force sent (default 1)        */
  int start_device;       /* 1 (default): runner start/stop also starts and
                             stops the device if it was not started        */
  double prefetch_lead;   /* periods: the servo wakes this much of a period
                             before each deadline to read the world into
                             the caches (tofu_world_prefetch), then sleeps
                             to the deadline (default 0.1: 100 us at 1 kHz;
                             0: no warm-up; in [0, 0.5])                  */
} tofu_runner_def;

TOFU_API tofu_runner_def tofu_runner_def_default(void);

typedef struct tofu_runner_stats {
  uint32_t struct_size;
  uint64_t ticks;          /* ticks run since the last start              */
  uint64_t overruns;       /* ticks that ended after the next deadline    */
  uint64_t missed_periods; /* deadlines skipped by the overrun policy     */
  uint64_t device_errors;  /* failed reads or writes                      */
  uint64_t world_errors;   /* failed ticks (e.g. TOFU_E_UNSTABLE)         */
  double achieved_rate;    /* Hz: (ticks - 1) / time from first to last tick */
  double jitter_p50_us;    /* |actual period - nominal period|, us        */
  double jitter_p99_us;
  double jitter_max_us;
  double tick_mean_us;     /* work per tick (read, step, write, publish)  */
  double tick_max_us;
  int realtime;            /* 1 if SCHED_FIFO was granted                 */
  int running;
  uint64_t stalls;         /* device calls that had not returned after the
                              stall limit: zero force was sent (watchdog) */
  double tick_p50_us;      /* the work per tick's median and 99th         */
  double tick_p99_us;      /* percentile, us (1 us bins, to 5 ms)         */
} tofu_runner_stats;

/* Counts of the world and device are read here, in the caller's thread. */
TOFU_API tofu_status tofu_runner_create(tofu_world* world, tofu_device* device,
                                        const tofu_runner_def* def, tofu_runner** out);
/* Stops it if running. NULL is ignored. */
TOFU_API void tofu_runner_destroy(tofu_runner* runner);
/* Starts the servo thread (TOFU_E_STATE if running); resets the stats. */
TOFU_API tofu_status tofu_runner_start(tofu_runner* runner);
/* Joins the servo thread, then ramps the force down to zero (at most 100 ms).
   Stopping a stopped runner is OK.
   The watchdog: while running, a device call (read_state or write_force)
   that has not returned after the stall limit, max(50 ms, 5 periods), is
   counted in stats.stalls and zero force is sent to the device from the
   watchdog's thread. Stop returns within the stall limit plus the world tick
   in progress plus the 100 ms ramp-down. If the servo is still blocked in a
   device call past the stall limit, stop gives up on it: zero force is sent,
   the call returns TOFU_E_DEVICE, and the device stays busy (its calls give
   TOFU_E_STATE, tofu_device_close is deferred) until the plugin returns;
   the servo thread then ends without touching the world or the runner. */
TOFU_API tofu_status tofu_runner_stop(tofu_runner* runner);
TOFU_API tofu_status tofu_runner_get_stats(const tofu_runner* runner, tofu_runner_stats* out);
/* The sentence of the last device or world error on the servo thread ("" if none). */
TOFU_API tofu_status tofu_runner_last_error(const tofu_runner* runner, char* buffer,
                                            size_t size);

/*
 * A consistent picture of the simulation after one tick, for a renderer.
 * The caller owns the arrays: set positions/spring_alive to buffers of
 * node_capacity nodes and spring_capacity springs (or NULL to skip them).
 * tofu_runner_snapshot fills every field from the same tick.
 *
 * How it never blocks the servo thread: the servo writes each tick into the
 * back slot of a triple buffer and publishes it with one atomic exchange;
 * the reader takes the newest published slot with another exchange and
 * copies from it while the servo goes on writing the other two slots.
 * Readers take a mutex among themselves only.
 */
typedef struct tofu_snapshot {
  uint32_t struct_size;
  uint64_t tick;            /* world tick after this step (0: none yet)   */
  uint64_t runner_tick;     /* servo ticks since start                    */
  size_t node_count;        /* out */
  size_t spring_count;      /* out */
  double* positions;        /* in: 3*node_capacity doubles, or NULL       */
  size_t node_capacity;     /* in */
  uint8_t* spring_alive;    /* in: spring_capacity bytes, or NULL         */
  size_t spring_capacity;   /* in */
  double tool_position[3];  /* device pose used for this tick             */
  double tool_orientation[4];
  uint32_t buttons;
  double force_sent[3];     /* N, to the device after scaling             */
  tofu_step_report report;  /* the world's report after this tick        */
  /* Sum written with the snapshot so a reader can check it is whole:
     tofu_snapshot_checksum() of the same fields gives the same value. */
  uint64_t checksum;
} tofu_snapshot;

TOFU_API tofu_snapshot tofu_snapshot_default(void);
/* Copies the newest published snapshot. TOFU_E_INVALID_ARGUMENT if a given
   buffer is too small (node_count and spring_count are still set). */
TOFU_API tofu_status tofu_runner_snapshot(tofu_runner* runner, tofu_snapshot* inout);
/* The checksum of tick, node positions and spring flags (the arrays must be
   present): mixes each 64-bit word; documented so any binding can recompute it. */
TOFU_API uint64_t tofu_snapshot_checksum(const tofu_snapshot* snapshot);

#ifdef __cplusplus
}
#endif

#endif /* TOFU_TOFU_DEVICE_H */
