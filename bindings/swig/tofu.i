/*
 * tofu.i: SWIG interface of libtofu's C ABI (tofu.h, tofu_device.h), for
 * C# hosts such as game engines. Generates the namespace Tofu.Native (class
 * TofuNative with the tofu_* functions, a proxy class per struct, C# enums)
 * and the native glue library libtofu_csharp.so; bindings/swig/Tofu.cs adds
 * the small idiomatic layer (Tofu.Mesh, Tofu.World, ... : IDisposable).
 *
 * What the typemaps do:
 *  - every function returning tofu_status throws Tofu.TofuException (status
 *    and tofu_last_error()) when the status is not TOFU_OK;
 *  - the out-handle parameters (tofu_mesh** out, ...) are C# `out` handles;
 *  - input arrays (nodes, tets, springs, position[3], orientation[4],
 *    force[3]) are double[] / uint[];
 *  - the state arrays come out as double[] / uint[] / byte[] copies through
 *    the tofu_cs_* helpers below, which check the length they are given;
 *  - fixed arrays inside structs (size[3], gravity[3], tool_force[3], ...)
 *    are read and written through get_X/set_X methods with double[].
 */
%module(docstring="libtofu C ABI") TofuNative

%{
#include <stdlib.h>
#include <string.h>

#include "tofu/tofu.h"
#include "tofu/tofu_device.h"

static void tofu_cs_copy3(double* out3, const double* v) {
  out3[0] = v[0]; out3[1] = v[1]; out3[2] = v[2];
}
%}

%include <stdint.i>
%include <arrays_csharp.i>
%include <typemaps.i>

#define TOFU_API

/* ------------------------------------------------------------- errors */

%typemap(csout, excode=SWIGEXCODE) tofu_status {
    tofu_status ret = (tofu_status)$imcall;$excode
    if (ret != tofu_status.TOFU_OK)
      throw new global::Tofu.TofuException(ret, TofuNative.tofu_last_error());
    return ret;
  }

/* -------------------------------------------------------- out handles */

%define TOFU_OUT_HANDLE(TYPE)
%typemap(ctype) TYPE** out "void**"
%typemap(imtype) TYPE** out "out global::System.IntPtr"
%typemap(cstype) TYPE** out "out $*csclassname"
%typemap(csin,
         pre="    global::System.IntPtr temp$csinput = global::System.IntPtr.Zero;",
         post="      $csinput = temp$csinput == global::System.IntPtr.Zero ? null : new $*csclassname(temp$csinput, false);")
         TYPE** out "out temp$csinput"
%typemap(in) TYPE** out %{ $1 = ($1_ltype)$input; %}
%enddef

TOFU_OUT_HANDLE(tofu_mesh)
TOFU_OUT_HANDLE(tofu_world)
TOFU_OUT_HANDLE(tofu_device)
TOFU_OUT_HANDLE(tofu_runner)

/* ------------------------------------------------------- input arrays */

%apply double INPUT[] { const double* nodes, const double* positions_in,
                        const double* velocities_in, const double* in3, const double* points_in }
%apply double INPUT[] { const double position[3], const double orientation[4], const double force[3] }
%apply unsigned int INPUT[] { const uint32_t* tets, const uint32_t* springs }
%apply double OUTPUT[] { double position[3], double orientation[4], double* out_doubles, double* out3 }
%apply unsigned int OUTPUT[] { uint32_t* out_uints }
%apply unsigned char OUTPUT[] { uint8_t* out_bytes }
/* Scalar results (tofu_world_stable_time_step, tofu_world_fragment_count): C# `out`. */
%apply double* OUTPUT { double* out }
%apply unsigned long* OUTPUT { size_t* out }

/* The raw pointer accessors and calls that do not suit C#: use the
   tofu_cs_* copies below (or Tofu.World's properties) instead. */
%ignore tofu_mesh_rest_positions;
%ignore tofu_mesh_springs;
%ignore tofu_mesh_rest_lengths;
%ignore tofu_mesh_tets;
%ignore tofu_mesh_tet_springs;
%ignore tofu_mesh_surface_flags;
%ignore tofu_world_positions;
%ignore tofu_world_velocities;
%ignore tofu_world_masses;
%ignore tofu_world_damping;
%ignore tofu_world_spring_alive;
%ignore tofu_world_set_state;
%ignore tofu_device_list;
%ignore tofu_runner_last_error;
%ignore tofu_device_plugin;              /* the plugin side: callbacks */
%ignore tofu_device_plugin_entry_fn;
/* Pointers and fixed arrays inside structs: reached through %extend below. */
%ignore tofu_mesh_def::vertices;
%ignore tofu_mesh_def::triangles;
%ignore tofu_mesh_def::size;
%ignore tofu_mesh_def::origin;
%ignore tofu_tool_def::points;
%ignore tofu_world_def::gravity;
%ignore tofu_world_def::enqueue_task;    /* a host's task system: C callbacks */
%ignore tofu_world_def::finish_task;
%ignore tofu_world_def::task_context;
%ignore tofu_step_report::tool_force;
%ignore tofu_step_report::tool_force_filtered;
%ignore tofu_device_state::position;
%ignore tofu_device_state::orientation;
%ignore tofu_device_state::velocity;
%ignore tofu_device_info::workspace_min;
%ignore tofu_device_info::workspace_max;
%ignore tofu_device_stats::last_force_sent;
%ignore tofu_snapshot::positions;
%ignore tofu_snapshot::spring_alive;
%ignore tofu_snapshot::tool_position;
%ignore tofu_snapshot::tool_orientation;
%ignore tofu_snapshot::force_sent;
%ignore tofu_snapshot_checksum;

%include "tofu/tofu.h"
%include "tofu/tofu_plugin.h"
%include "tofu/tofu_device.h"


/* Output structs made from C# start with their struct_size set. */
%define TOFU_SIZED_STRUCT(TYPE)
%extend TYPE {
  TYPE() {
    TYPE* p = (TYPE*)calloc(1, sizeof(TYPE));
    if (p) p->struct_size = (uint32_t)sizeof(TYPE);
    return p;
  }
}
%enddef
TOFU_SIZED_STRUCT(tofu_mesh_info)
TOFU_SIZED_STRUCT(tofu_step_report)
TOFU_SIZED_STRUCT(tofu_device_state)
TOFU_SIZED_STRUCT(tofu_device_info)
TOFU_SIZED_STRUCT(tofu_device_stats)
TOFU_SIZED_STRUCT(tofu_runner_stats)

%extend tofu_mesh_def {
  void get_size(double* out3) { tofu_cs_copy3(out3, $self->size); }
  void set_size(const double* in3) { for (int i = 0; i < 3; ++i) $self->size[i] = in3[i]; }
  void get_origin(double* out3) { tofu_cs_copy3(out3, $self->origin); }
  void set_origin(const double* in3) { for (int i = 0; i < 3; ++i) $self->origin[i] = in3[i]; }
}
%extend tofu_world_def {
  void get_gravity(double* out3) { tofu_cs_copy3(out3, $self->gravity); }
  void set_gravity(const double* in3) { for (int i = 0; i < 3; ++i) $self->gravity[i] = in3[i]; }
}
%extend tofu_step_report {
  void get_tool_force(double* out3) { tofu_cs_copy3(out3, $self->tool_force); }
  void get_tool_force_filtered(double* out3) { tofu_cs_copy3(out3, $self->tool_force_filtered); }
}
%extend tofu_device_state {
  void get_position(double* out3) { tofu_cs_copy3(out3, $self->position); }
  void get_velocity(double* out3) { tofu_cs_copy3(out3, $self->velocity); }
}
%extend tofu_device_info {
  void get_workspace_min(double* out3) { tofu_cs_copy3(out3, $self->workspace_min); }
  void get_workspace_max(double* out3) { tofu_cs_copy3(out3, $self->workspace_max); }
}
%extend tofu_device_stats {
  void get_last_force_sent(double* out3) { tofu_cs_copy3(out3, $self->last_force_sent); }
}
%extend tofu_snapshot {
  void get_tool_position(double* out3) { tofu_cs_copy3(out3, $self->tool_position); }
  void get_force_sent(double* out3) { tofu_cs_copy3(out3, $self->force_sent); }
}

/* ---------------------------------------------- copies of the arrays */

%inline %{
/* Each copies min(capacity, the array's length) values of a library array
   into a C# array and returns how many it copied (0 for a null handle). */
size_t tofu_cs_world_positions(const tofu_world* world, double* out_doubles, size_t capacity) {
  size_t n = world ? 3 * tofu_world_node_count(world) : 0;
  if (n > capacity) n = capacity;
  if (n) memcpy(out_doubles, tofu_world_positions(world), n * sizeof(double));
  return n;
}
size_t tofu_cs_world_velocities(const tofu_world* world, double* out_doubles, size_t capacity) {
  size_t n = world ? 3 * tofu_world_node_count(world) : 0;
  if (n > capacity) n = capacity;
  if (n) memcpy(out_doubles, tofu_world_velocities(world), n * sizeof(double));
  return n;
}
size_t tofu_cs_world_masses(const tofu_world* world, double* out_doubles, size_t capacity) {
  size_t n = world ? tofu_world_node_count(world) : 0;
  if (n > capacity) n = capacity;
  if (n) memcpy(out_doubles, tofu_world_masses(world), n * sizeof(double));
  return n;
}
static size_t tofu_cs_spring_count(const tofu_mesh* mesh) {
  tofu_mesh_info info;
  info.struct_size = sizeof info;
  return mesh && tofu_mesh_get_info(mesh, &info) == TOFU_OK ? info.spring_count : 0;
}
size_t tofu_cs_world_spring_alive(const tofu_world* world, uint8_t* out_bytes, size_t capacity) {
  size_t n = world ? tofu_cs_spring_count(tofu_world_mesh(world)) : 0;
  if (n > capacity) n = capacity;
  if (n) memcpy(out_bytes, tofu_world_spring_alive(world), n);
  return n;
}
size_t tofu_cs_mesh_rest_positions(const tofu_mesh* mesh, double* out_doubles, size_t capacity) {
  tofu_mesh_info info;
  info.struct_size = sizeof info;
  size_t n = mesh && tofu_mesh_get_info(mesh, &info) == TOFU_OK ? 3 * info.node_count : 0;
  if (n > capacity) n = capacity;
  if (n) memcpy(out_doubles, tofu_mesh_rest_positions(mesh), n * sizeof(double));
  return n;
}
size_t tofu_cs_mesh_rest_lengths(const tofu_mesh* mesh, double* out_doubles, size_t capacity) {
  size_t n = tofu_cs_spring_count(mesh);
  if (n > capacity) n = capacity;
  if (n) memcpy(out_doubles, tofu_mesh_rest_lengths(mesh), n * sizeof(double));
  return n;
}
size_t tofu_cs_mesh_springs(const tofu_mesh* mesh, uint32_t* out_uints, size_t capacity) {
  size_t n = 2 * tofu_cs_spring_count(mesh);
  if (n > capacity) n = capacity;
  if (n) memcpy(out_uints, tofu_mesh_springs(mesh), n * sizeof(uint32_t));
  return n;
}
/* positions_in / velocities_in: 3 * node_count values each, or null. */
tofu_status tofu_cs_world_set_state(tofu_world* world, const double* positions_in,
                                    const double* velocities_in) {
  return tofu_world_set_state(world, positions_in, velocities_in);
}
/* A convex-hull tool from points_in (3 * point_count values, copied by set_tool). */
tofu_status tofu_cs_world_set_hull_tool(tofu_world* world, const double* points_in, size_t point_count) {
  tofu_tool_def t = tofu_tool_round_stick();
  t.shape = TOFU_TOOL_CONVEX_HULL;
  t.points = points_in;
  t.point_count = point_count;
  return tofu_world_set_tool(world, &t);
}
%}
