/*
 * libtofu scenes: one JSON file describes one run (the object, material,
 * integrator, tool, motion or device, duration and outputs); see
 * docs/scene-format.md for every key, its default and its unit.
 *
 * Only what a scene names is built: a scene without pictures never creates
 * a renderer, one without a recording never opens HDF5, one without a
 * device loads no plugin. Unknown keys, wrong types and out-of-range values
 * are TOFU_E_PARSE with the key path in tofu_last_error()
 * ("tool.radius: must be > 0, got -1").
 *
 * Optional part: built with nlohmann-json (TOFU_WITH_SCENE); without it
 * every call returns TOFU_E_UNSUPPORTED.
 */
#ifndef TOFU_TOFU_SCENE_H
#define TOFU_TOFU_SCENE_H

#include <stddef.h>
#include <stdint.h>

#include "tofu.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct tofu_scene tofu_scene;

/* Reads and checks a scene file: a regular file of at most 16 MiB (a FIFO
   or a device is TOFU_E_IO). A relative object.file or motion.plugin path
   is taken from the scene file's folder, a relative outputs.directory from
   the current directory. Two outputs on one file, and a checkpoint time
   after the end of the run, are TOFU_E_PARSE. */
TOFU_API tofu_status tofu_scene_load(const char* path, tofu_scene** out);
/* The same from a JSON text; base_dir resolves a relative object.file
   (NULL: the current directory). */
TOFU_API tofu_status tofu_scene_parse(const char* json, const char* base_dir, tofu_scene** out);
/* The same with overrides, each "key.path=value" (tofu-run --set): applied
   in order to the JSON before it is checked, so a bad value is reported as
   in a file. The key path is dot-separated with [i] for array elements
   ("motion.start[1]=0.02"); objects on the way are made, an index must
   exist. The value is JSON ("50", "true", "[0, 0.02, 0]", "\"xpbd\"") or,
   when it is not JSON, a string ("xpbd"). TOFU_E_PARSE names the key. */
TOFU_API tofu_status tofu_scene_load_with(const char* path, const char* const* sets, size_t set_count,
                                          tofu_scene** out);
TOFU_API tofu_status tofu_scene_parse_with(const char* json, const char* base_dir, const char* const* sets,
                                           size_t set_count, tofu_scene** out);
TOFU_API void tofu_scene_destroy(tofu_scene* scene);
/* The embedded default scene, the paper's experiment (section 3.2): a 3 cm,
   30 g cube pressed to the bottom by the 8 mm round stick at 1 mm/s with
   Table 1's parameters, outputs under ./tofu-out/. A static string. */
TOFU_API const char* tofu_scene_default_json(void);

typedef enum tofu_scene_motion {
  TOFU_SCENE_MOTION_NONE = 0,      /* the tool stays where it is placed      */
  TOFU_SCENE_MOTION_WAYPOINTS = 1, /* scripted waypoints (or "press")        */
  TOFU_SCENE_MOTION_DEVICE = 2     /* a device plugin drives the tool        */
} tofu_scene_motion;

/* What a scene describes; strings are owned by the scene. Written to at
   most the caller's struct_size bytes (0: the whole struct), like every
   output. It holds three defs by value, so its layout is theirs too: under
   the growth rule a struct grows only at its end, and a field after a def
   would move if the def grew. So tofu_mesh_def, tofu_world_def and
   tofu_tool_def are frozen as they are here (their struct_size stays), and
   what a scene will need beyond them is appended to tofu_scene_info itself,
   after has_checkpoint. */
typedef struct tofu_scene_info {
  uint32_t struct_size;
  const char* name;
  tofu_mesh_def mesh;          /* shape, size, spacing (vertices unused)  */
  const char* mesh_file;       /* resolved path of object.file, or NULL   */
  tofu_world_def world;        /* material, integrator, tau, features     */
  int has_tool;
  tofu_tool_def tool;          /* points owned by the scene               */
  int32_t motion;              /* tofu_scene_motion                        */
  const char* device_plugin;   /* motion.plugin, or NULL                  */
  double duration;             /* s, simulated                            */
  uint64_t ticks;              /* duration / time_step, rounded           */
  const char* output_directory;/* resolved                                */
  int has_force_csv, has_recording, has_pictures, has_checkpoint;
} tofu_scene_info;

TOFU_API tofu_status tofu_scene_get_info(const tofu_scene* scene, tofu_scene_info* out);
/* Pose of the scripted motion at simulated time t (s): position (m) and
   orientation (w, x, y, z). TOFU_E_STATE for a device or no-motion scene. */
TOFU_API tofu_status tofu_scene_tool_pose(const tofu_scene* scene, double t, double position[3],
                                          double orientation[4]);

/* The world a scene describes, for a host that drives it itself (or hands
   it back to tofu_scene_run through tofu_scene_run_def.world):
   tofu_scene_build_mesh builds the scene's object (a primitive or
   object.file); tofu_scene_create_world makes the scene's world on `mesh`
   (this scene's mesh, or one built from the same object section, shared by
   many worlds), sets its tool and places the tool where tofu_scene_run
   starts it: the scripted motion's pose at t = 0, else tool.position and
   tool.orientation. The caller destroys the world before the mesh. */
TOFU_API tofu_status tofu_scene_build_mesh(const tofu_scene* scene, tofu_mesh** out);
TOFU_API tofu_status tofu_scene_create_world(const tofu_scene* scene, const tofu_mesh* mesh, tofu_world** out);

/* Called about every progress_interval seconds of wall time, and at the end. */
typedef void (*tofu_scene_progress_fn)(void* user, uint64_t tick, uint64_t total_ticks,
                                       double sim_time, double ticks_per_second);
/* Called after every tick of the run, on the run's thread, with the world
   (after its tick; the callback may read it, not step it) and that tick's
   report. TOFU_OK goes on; any other status stops the run after this tick:
   its outputs are closed and written as at its end, and tofu_scene_run
   returns that status ("stopped by on_tick at tick K"). */
typedef tofu_status (*tofu_scene_tick_fn)(void* user, tofu_world* world, const tofu_step_report* report);

typedef struct tofu_scene_run_def {
  uint32_t struct_size;
  const char* output_directory; /* NULL: the scene's outputs.directory     */
  tofu_scene_progress_fn progress; /* NULL: none                            */
  void* user;                   /* passed to progress and on_tick          */
  double progress_interval;     /* s of wall time (0.1)                    */
  int skip_unsupported_outputs; /* 1: a recording, picture or checkpoint
                                   output whose part is not built is skipped
                                   (and flagged in the summary) instead of
                                   failing the run with TOFU_E_UNSUPPORTED (0) */
  const volatile int* cancel;   /* NULL: none. Read between ticks: once it is
                                   non-zero the run stops there and ends as at
                                   its end (recording and XDMF closed, CSV and
                                   summary written, summary.cancelled = 1) and
                                   returns TOFU_OK. A signal handler may set it
                                   (a volatile sig_atomic_t is an int here). */
  tofu_scene_tick_fn on_tick;   /* NULL: none                              */
  tofu_world* world;            /* NULL: the run builds the scene's world
                                   (and destroys it at the end). Else the run
                                   ticks this one, the caller's (from
                                   tofu_scene_create_world), from where it is:
                                   the scripted pose of tick k is the pose at
                                   the world's own time, and the world is left
                                   as the last tick made it. */
  uint64_t ticks;               /* 0: the scene's (duration / time_step); else
                                   this many ticks                          */
  int no_outputs;               /* 1: none of the scene's outputs is written
                                   (what a sweep point or a host's own record
                                   wants); the summary is still filled (0) */
} tofu_scene_run_def;

TOFU_API tofu_scene_run_def tofu_scene_run_def_default(void);

typedef struct tofu_scene_summary {
  uint32_t struct_size;
  size_t node_count, surface_node_count, spring_count, tet_count;
  uint64_t ticks;              /* done by this run                        */
  double sim_time;             /* s                                       */
  double wall_seconds;         /* the tick loop only                      */
  double ticks_per_second;
  size_t springs_cut;
  double first_cut_time;       /* s, -1 when nothing was cut              */
  size_t fragments;            /* connected groups over alive springs     */
  double peak_force[3];        /* N, filtered (eq 7) at the peak of |F_b| */
  double peak_force_y;         /* N, the largest filtered Y (downward press) */
  double final_force[3];       /* N, filtered, at the end                 */
  uint64_t frames_recorded;
  uint64_t pictures_written;
  uint64_t csv_rows;
  /* With skip_unsupported_outputs: 1 for each output skipped. */
  int recording_skipped, pictures_skipped, checkpoint_skipped;
  int cancelled;               /* 1: stopped early by run_def.cancel       */
  uint64_t movie_frames;       /* frames of outputs.movie                 */
} tofu_scene_summary;

/* Builds what the scene names, runs it from start to end and writes its
   outputs. Every output is checked through its close: a failed write (a
   full disk) is TOFU_E_IO naming the file. The summary is filled as far as
   the run got, even on failure. Driven by a device, the tool stays where
   the scene placed it until the device gives its first good pose. */
TOFU_API tofu_status tofu_scene_run(const tofu_scene* scene, const tofu_scene_run_def* def,
                                    tofu_scene_summary* out);

#ifdef __cplusplus
}
#endif

#endif /* TOFU_TOFU_SCENE_H */
