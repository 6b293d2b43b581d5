/*
 * libtofu: real-time destruction of a soft, brittle object by a rigid stick.
 *
 * The core C ABI: status codes, the immutable mesh (shape -> tetrahedral
 * spring network), the mutable world (fixed-step tick, cutting, reaction
 * force) and the tool. Units are SI, +Y is up, orientations are unit
 * quaternions (w, x, y, z). Arrays are contiguous doubles x0,y0,z0,x1,...
 *
 * Conventions (see docs/architecture.md):
 *  - every fallible call returns a tofu_status; on failure tofu_last_error()
 *    holds a sentence about it and no object has changed;
 *  - definition structs are made by their _default() function, then edited;
 *    each starts with struct_size so the ABI can grow: new fields are only
 *    appended, a def is read as the library's defaults then the caller's
 *    first struct_size bytes (an older, smaller def gets the defaults for
 *    the rest), and an output struct is written to at most the caller's
 *    struct_size bytes, which then says how many were (0: the whole
 *    struct); under 4 bytes is TOFU_E_INVALID_ARGUMENT;
 *  - destroy functions accept NULL;
 *  - enum-valued fields of structs are int32_t, the enum named in their
 *    comment (as MuJoCo's mjmodel.h does), so the layout does not depend on
 *    the compiler's choice of an enum's size; the enums name the values.
 */
#ifndef TOFU_TOFU_H
#define TOFU_TOFU_H

#include <stddef.h>
#include <stdint.h>

#include "tofu_export.h"

#ifdef __cplusplus
extern "C" {
#endif

#define TOFU_VERSION_MAJOR 0
#define TOFU_VERSION_MINOR 2
#define TOFU_VERSION_PATCH 0
#define TOFU_VERSION (TOFU_VERSION_MAJOR * 10000 + TOFU_VERSION_MINOR * 100 + TOFU_VERSION_PATCH)

/* ------------------------------------------------------------------ status */

typedef enum tofu_status {
  TOFU_OK = 0,
  TOFU_E_INVALID_ARGUMENT = -1, /* a parameter is NULL, NaN, out of range  */
  TOFU_E_OUT_OF_MEMORY = -2,
  TOFU_E_IO = -3,               /* a file could not be opened or read      */
  TOFU_E_PARSE = -4,            /* a file or string is malformed           */
  TOFU_E_UNSUPPORTED = -5,      /* the optional part was not built         */
  TOFU_E_UNSTABLE = -6,         /* tick rejected, state rolled back        */
  TOFU_E_DEVICE = -7,           /* a haptic device reported a fault        */
  TOFU_E_PLUGIN = -8,           /* a device plugin could not be loaded     */
  TOFU_E_STATE = -9,            /* the call is not valid in this state     */
  TOFU_E_INTERNAL = -10,        /* a fault of the library itself (a bug)   */
  TOFU_E_CANCELLED = -11        /* stopped early by tofu_world_cancel      */
} tofu_status;

/* MAJOR*10000 + MINOR*100 + PATCH of the library actually loaded. */
TOFU_API uint32_t tofu_version(void);
/* "MAJOR.MINOR.PATCH" of the library actually loaded (static, never NULL). */
TOFU_API const char* tofu_version_string(void);
/* Name of a status ("TOFU_E_INVALID_ARGUMENT"); never NULL. */
TOFU_API const char* tofu_status_string(tofu_status s);
/* Thread-local sentence about the last failure on this thread ("" if none).
   Valid until the next failing call on this thread. */
TOFU_API const char* tofu_last_error(void);

/* -------------------------------------------------------------------- mesh */

typedef struct tofu_mesh tofu_mesh;

typedef enum tofu_shape {
  TOFU_SHAPE_BOX = 0,       /* size[0..2]: full extents along X, Y, Z       */
  TOFU_SHAPE_SPHERE = 1,    /* radius                                       */
  TOFU_SHAPE_CYLINDER = 2,  /* radius, height; axis along Y                 */
  TOFU_SHAPE_TRIANGLES = 3  /* closed triangle mesh: vertices + triangles   */
} tofu_shape;

typedef struct tofu_mesh_def {
  uint32_t struct_size;
  int32_t shape;            /* tofu_shape (default TOFU_SHAPE_BOX)          */
  double size[3];           /* box extents, m (default 0.03 each)           */
  double radius;            /* sphere / cylinder radius, m (default 0.02)   */
  double height;            /* cylinder height, m (default 0.03)            */
  /* TOFU_SHAPE_TRIANGLES: a closed, consistently oriented triangle surface.
     The arrays are read during the build only. */
  const double* vertices;   /* 3*vertex_count                               */
  size_t vertex_count;
  const uint32_t* triangles;/* 3*triangle_count vertex indices              */
  size_t triangle_count;
  /* Placement. Primitives are built with the centre of their bottom at
     `origin` (default 0,0,0: bottom on y = 0, centred on the Y axis). A
     triangle shape is moved the same way when place_on_ground is 1
     (default), or kept in its own coordinates when 0. */
  double origin[3];
  int place_on_ground;
  /* Network. */
  double spacing;           /* FCC nearest-neighbour distance, m (0.0034)   */
  double snap_distance;     /* nodes closer than this to the surface are
                               moved onto it, m (0: spacing / 2)            */
  uint32_t relax_iterations;/* bubble-mesh iterations per phase (40)        */
  double min_tet_quality;   /* reject tets whose volume is below this
                               fraction of the ideal lattice tet (0.05)     */
} tofu_mesh_def;

typedef struct tofu_mesh_info {
  uint32_t struct_size;
  size_t node_count;
  size_t surface_node_count;
  size_t spring_count;
  size_t tet_count;
  double edge_length_min;   /* rest lengths, m */
  double edge_length_mean;
  double edge_length_max;
  double volume;            /* sum of tet volumes, m^3 */
} tofu_mesh_info;

/* The paper's object: 3 cm cube, 3.4 mm spacing, bottom face on y = 0. */
TOFU_API tofu_mesh_def tofu_mesh_def_default(void);
TOFU_API tofu_status tofu_mesh_build(const tofu_mesh_def* def, tofu_mesh** out);
/* The shape from a .obj or .stl (ASCII or binary) file; def gives spacing,
   placement and relaxation (its shape fields are ignored). def may be NULL. */
TOFU_API tofu_status tofu_mesh_build_from_file(const char* path, const tofu_mesh_def* def,
                                               tofu_mesh** out);
/* Import an outside tetrahedral mesh (TetGen, gmsh): indices, orientation
   (negative tets are refused, not flipped) and duplicates are checked. */
TOFU_API tofu_status tofu_mesh_from_tets(const double* nodes, size_t node_count,
                                         const uint32_t* tets, size_t tet_count,
                                         tofu_mesh** out);
/* A bare spring network without tets (chains, test rigs): node masses are
   spread by rest length, each spring giving half of its share to each end. */
TOFU_API tofu_status tofu_mesh_from_springs(const double* nodes, size_t node_count,
                                            const uint32_t* springs, size_t spring_count,
                                            tofu_mesh** out);
TOFU_API void tofu_mesh_destroy(tofu_mesh* mesh);
TOFU_API tofu_status tofu_mesh_get_info(const tofu_mesh* mesh, tofu_mesh_info* out);
TOFU_API const double* tofu_mesh_rest_positions(const tofu_mesh* mesh); /* 3*node_count  */
TOFU_API const uint32_t* tofu_mesh_springs(const tofu_mesh* mesh);      /* 2*spring_count */
TOFU_API const double* tofu_mesh_rest_lengths(const tofu_mesh* mesh);   /* spring_count   */
TOFU_API const uint32_t* tofu_mesh_tets(const tofu_mesh* mesh);         /* 4*tet_count    */
TOFU_API const uint32_t* tofu_mesh_tet_springs(const tofu_mesh* mesh);  /* 6*tet_count: edges
                                     (0,1) (0,2) (0,3) (1,2) (1,3) (2,3) of each tet */
TOFU_API const uint8_t* tofu_mesh_surface_flags(const tofu_mesh* mesh); /* node_count     */

/* -------------------------------------------------------------------- tool */

typedef enum tofu_tool_shape {
  TOFU_TOOL_CYLINDER = 0,   /* radius, length                               */
  TOFU_TOOL_BOX = 1,        /* width (local X), depth (local Z), length     */
  TOFU_TOOL_SPHERE = 2,     /* radius; centre at (0, radius, 0)             */
  TOFU_TOOL_CONVEX_HULL = 3 /* convex hull of points (local frame)          */
} tofu_tool_shape;

/* A convex rigid tool. Local frame: axis along +Y, tip at the origin, so a
   stick occupies 0 <= y <= length. */
typedef struct tofu_tool_def {
  uint32_t struct_size;
  int32_t shape;            /* tofu_tool_shape */
  double radius;            /* m */
  double width;             /* m, box extent along local X */
  double depth;             /* m, box extent along local Z */
  double length;            /* m, along local +Y */
  const double* points;     /* TOFU_TOOL_CONVEX_HULL: 3*point_count, copied */
  size_t point_count;
} tofu_tool_def;

TOFU_API tofu_tool_def tofu_tool_round_stick(void);    /* 8 mm diameter, 50 mm  */
TOFU_API tofu_tool_def tofu_tool_square_stick(void);   /* 6 x 6 mm, 50 mm       */
TOFU_API tofu_tool_def tofu_tool_diagonal_stick(void); /* 3 x 10 mm, 50 mm      */

/* ------------------------------------------------------------------- world */

typedef struct tofu_world tofu_world;

/* How step 3 advances the free nodes; the rest of the tick (tool, contact,
   cutting, reaction force) is the same for all. docs/accuracy.md compares
   them; tofu_world_stable_time_step tells how large tau may be. */
typedef enum tofu_integrator {
  TOFU_INTEGRATOR_EXPONENTIAL = 0,      /* the paper's eqs 3-4: exact for a
                                           constant force, explicit in the springs */
  TOFU_INTEGRATOR_SYMPLECTIC_EULER = 1, /* v += h f/m, damping implicit, x += h v  */
  TOFU_INTEGRATOR_IMPLICIT_EULER = 2,   /* linearized backward Euler (Baraff and
                                           Witkin), sparse conjugate gradient      */
  TOFU_INTEGRATOR_XPBD = 3              /* extended position-based dynamics:
                                           springs as constraints of compliance 1/k */
} tofu_integrator;

/* Parts a scene may switch off: an off part allocates nothing and costs
   nothing per tick. */
enum {
  TOFU_FEATURE_CUTTING = 1u << 0,         /* eq 8                           */
  TOFU_FEATURE_FRICTION = 1u << 1,        /* static / dynamic on tool+ground*/
  TOFU_FEATURE_GROUND = 1u << 2,          /* the plane y = ground_height    */
  TOFU_FEATURE_ENERGY = 1u << 3,          /* kinetic/potential in the report*/
  TOFU_FEATURE_RENDER_GEOMETRY = 1u << 4, /* visible surface triangles      */
  TOFU_FEATURE_ALL = 0x1Fu
};

/* The material's model (tofu_material.model). */
enum {
  TOFU_MODEL_PAPER = 0,  /* the paper's spring network: eq 5 springs of
                            constant k, eq 2 damping of absolute velocity,
                            eq 8 cutting                                  */
  TOFU_MODEL_SOLID = 1   /* an elastic solid in physical units: stable
                            neo-Hookean tetrahedra (E, nu) that keep their
                            volume, Kelvin-Voigt viscosity that does not
                            resist rigid motion, and edges that break past
                            a tensile or a compressive strain
                            (docs/material.md)                            */
};

/* Units are SI. The first six fields are the paper's (Table 1); the solid
   model reads friction from them and ignores spring_k, damping_alpha and
   stretch_limit. */
typedef struct tofu_material {
  double total_mass;        /* kg, spread over the nodes by volume; 0: from
                               density (paper 0.030, solid 0)              */
  double spring_k;          /* N/m, every spring (paper model, 30)          */
  double damping_alpha;     /* alpha of eq 2 (paper model, 30)              */
  double stretch_limit;     /* l_p of eq 8, > 1 (paper model, 1.3)          */
  double friction_static;   /* (paper 3.0, solid 0.3)                       */
  double friction_dynamic;  /* <= friction_static (paper 1.5, solid 0.2)    */
  int32_t model;            /* TOFU_MODEL_* (default TOFU_MODEL_SOLID)      */
  double density;           /* kg/m^3, when total_mass is 0 (solid 1110)    */
  double youngs_modulus;    /* E, Pa (solid 12000)                          */
  double poisson_ratio;     /* nu, in [0, 0.5) (solid 0.45)                 */
  double viscosity;         /* eta, Pa s: Kelvin-Voigt shear viscosity (solid 2) */
  double fracture_strain;   /* an edge of rest length fracture_length breaks
                               past this tensile engineering strain, > 0
                               (solid 0.20)                                 */
  double crush_strain;      /* ... or past this compressive one, in (0, 1)
                               (solid 0.45)                                 */
  double absolute_damping;  /* 1/s: optional damping of absolute velocity,
                               c_i = m_i * this (solid 0: none)            */
  double fracture_length;   /* m: an edge of rest length l0 breaks past the
                               strains above times sqrt(fracture_length/l0),
                               so a crack takes the same energy per area at
                               any spacing (solid 0.0034; 0: no scaling)    */
} tofu_material;

/* A host's task system for the tick's threads (tofu_world_def.enqueue_task,
   finish_task), as Box2D v3's b2WorldDef.enqueueTask/finishTask. For each
   pass the world calls enqueue_task(task, task_data, task_context)
   threads - 1 times, runs its own share, then finish_task(handle,
   task_context) on each handle it got back, before the pass ends. The host
   runs task(task_data) once per enqueue, on any thread; enqueue_task may
   also run it at once and return NULL (then it is not finished). The
   callbacks are called from the thread that steps the world only. */
typedef void tofu_task_fn(void* task_data);
typedef void* tofu_enqueue_task_fn(tofu_task_fn* task, void* task_data, void* task_context);
typedef void tofu_finish_task_fn(void* handle, void* task_context);

/* tofu_world_def holds tofu_material by value (and tofu_scene_info holds
   tofu_world_def): so that the fields after it never move, tofu_material is
   frozen as it is here, and new parameters are appended to tofu_world_def. */
typedef struct tofu_world_def {
  uint32_t struct_size;
  tofu_material material;
  double time_step;         /* tau, s (0.001)                               */
  uint32_t substeps;        /* s integration steps of tau/s per tick; 0: as
                               many as the stable step needs (paper 1,
                               solid 0), tofu_world_get_def tells how many */
  int32_t integrator;       /* tofu_integrator (paper: EXPONENTIAL)         */
  double gravity[3];        /* m/s^2 (0, -9.81, 0)                          */
  double ground_height;     /* m (0)                                        */
  uint32_t force_filter_window; /* ticks averaged into F_b, eq 7 (5)        */
  uint32_t features;        /* TOFU_FEATURE_* bits (TOFU_FEATURE_ALL)       */
  /* Iterative integrators: XPBD constraint sweeps per substep (0: 1, as in
     Macklin's small steps); implicit Euler's conjugate-gradient cap (0: 200)
     and its relative residual (0: 1e-10). */
  uint32_t solver_iterations;
  double solver_tolerance;
  /* Threads the tick's spring and node passes may run on, the caller's
     among them (0 or 1: the caller's alone; at most 64). A world uses at
     most one thread per 16,384 springs (fewer would cost more than they
     save; docs/performance.md), and in the solid model at most one per
     8,192 tets (its element passes run in chunks of that many). The
     results are the same, bit for bit, for any number. */
  uint32_t threads;
  /* The host's task system those threads come from (tofu_task_fn above),
     both set or both NULL: the library's own pool of threads - 1 workers,
     the default. task_context is handed back to both. */
  tofu_enqueue_task_fn* enqueue_task;
  tofu_finish_task_fn* finish_task;
  void* task_context;
  /* The tick guard (1, the default; 0: off): a tick that goes non-finite,
     flies apart or gains energy nothing put in is rolled back whole and
     returns TOFU_E_UNSTABLE. It runs whatever `features` says (the
     TOFU_FEATURE_* bits choose what the report holds); off, no tick is
     tested or rolled back, and a failed solver leaves what its tick made
     (docs/architecture.md, the tick guard). */
  /* (After the task fields: a field in the padding that ended the struct
     before them would read an older caller's padding bytes.) */
  uint32_t guard;
} tofu_world_def;

typedef struct tofu_step_report {
  uint32_t struct_size;
  double time;                     /* s, simulated                          */
  uint64_t tick;                   /* ticks done                            */
  double tool_force[3];            /* N, eq 6: object on tool, this tick    */
  double tool_force_filtered[3];   /* N, eq 7: mean of the last window      */
  size_t contact_count;            /* nodes held on the tool                */
  size_t ground_contact_count;     /* nodes held on the ground              */
  size_t springs_cut_last_tick;
  size_t springs_alive;
  double kinetic_energy;           /* J (TOFU_FEATURE_ENERGY, else 0)       */
  double potential_energy;         /* J: springs + gravity about y = 0      */
  /* Where the last tick's time went, s of wall time (steady clock), as
     Box2D's b2Profile and MuJoCo's mjData.timer: for profiling, not for
     results (0 before the first tick; docs/architecture.md, one tick). */
  double time_contacts;            /* the tool's move and its contacts      */
  double time_substeps;            /* the integrator's substeps             */
  double time_closing_pass;        /* the cuts, the forces and the energy   */
  double time_guard;               /* the rollback copy and the tests       */
} tofu_step_report;

/* The model a user gets without choosing (docs/material.md). */
TOFU_API tofu_world_def tofu_world_def_default(void);
/* The paper's model exactly: Table 1, eqs 1-8, tau = 1 ms, all features on. */
TOFU_API tofu_world_def tofu_world_def_paper(void);
/* The mesh must outlive the world; any number of worlds may share it. */
TOFU_API tofu_status tofu_world_create(const tofu_mesh* mesh, const tofu_world_def* def,
                                       tofu_world** out);
TOFU_API void tofu_world_destroy(tofu_world* world);
/* Set or replace the tool (NULL: no tool). The tool starts at the origin
   with identity orientation until a pose is set. */
TOFU_API tofu_status tofu_world_set_tool(tofu_world* world, const tofu_tool_def* tool);
/* Target pose of the tool for the next tick; orientation (w,x,y,z) may be
   NULL for identity and is normalised. The first pose after set_tool places
   the tool there at once (no sweep). */
TOFU_API tofu_status tofu_world_set_tool_pose(tofu_world* world, const double position[3],
                                              const double orientation[4]);
TOFU_API tofu_status tofu_world_get_tool_pose(const tofu_world* world, double position[3],
                                              double orientation[4]);
/* Advance `ticks` fixed ticks of tau. On a failure the ticks before the
   failing one stay done (report.tick counts them). */
TOFU_API tofu_status tofu_world_step(tofu_world* world, uint32_t ticks);
/* Ask tofu_world_step to stop: it checks before every tick, and once asked
   returns TOFU_E_CANCELLED there ("cancelled after K of N ticks"), the
   ticks before it done and whole, none half done. The request stays until
   a tofu_world_step takes it: one made while no step runs cancels the next
   step (even one of 0 ticks) before its first tick. The only call that may
   be made on a world while another thread steps it; it sets an atomic
   flag and nothing else, so a signal handler may make it too (on a
   world that is not NULL). */
TOFU_API tofu_status tofu_world_cancel(tofu_world* world);
TOFU_API tofu_status tofu_world_get_report(const tofu_world* world, tofu_step_report* out);
TOFU_API tofu_status tofu_world_get_def(const tofu_world* world, tofu_world_def* out);
TOFU_API const tofu_mesh* tofu_world_mesh(const tofu_world* world);

/* State arrays live in place for the world's whole life. */
TOFU_API size_t tofu_world_node_count(const tofu_world* world);
TOFU_API const double* tofu_world_positions(const tofu_world* world);   /* 3*node_count */
TOFU_API const double* tofu_world_velocities(const tofu_world* world);  /* 3*node_count */
TOFU_API const double* tofu_world_masses(const tofu_world* world);      /* m_i          */
TOFU_API const double* tofu_world_damping(const tofu_world* world);     /* c_i, eq 2    */
TOFU_API const uint8_t* tofu_world_spring_alive(const tofu_world* world); /* 0 = cut   */
/* Largest tau (s) at which the world's integrator stays stable with its
   current springs, masses and substeps, from the largest eigenvalue of the
   mass-weighted stiffness (power iteration). +inf for the unconditionally
   stable integrators (implicit Euler, XPBD). */
TOFU_API tofu_status tofu_world_stable_time_step(const tofu_world* world, double* out);
/* Bytes of heap memory the world holds (not counting its mesh): what a
   scene pays for the parts it uses. */
TOFU_API size_t tofu_world_memory_bytes(const tofu_world* world);
/* Read the memory the next tick uses into the caches, changing nothing: a
   servo loop that sleeps between ticks calls it shortly before its deadline,
   so the tick starts with warm caches (tofu_runner does it itself;
   docs/performance.md, "The servo loop's tail"). It stops after
   max_seconds (> 0; INFINITY: all of it), the time left to the deadline,
   so a world too large to read in that time is read in part and the tick
   is not delayed. */
TOFU_API tofu_status tofu_world_prefetch(const tofu_world* world, double max_seconds);
/* Overwrite positions and/or velocities (either may be NULL); every value
   must be finite. Contacts are released. */
TOFU_API tofu_status tofu_world_set_state(tofu_world* world, const double* positions,
                                          const double* velocities);

/* --------------------------------------------------------- visible surface */

/* The visible surface of the object now (paper section 2.5, figure 6): per
   tet, the pieces are the groups of its nodes still joined by uncut edges,
   and a cut edge leaves on each side a stub of length l0/2 (at most half
   its current length). Outer faces are the parts of tet faces on the mesh
   boundary that a piece keeps; fracture faces are the walls a cut edge
   opens inside its tets, drawn from both sides. Triangles wind
   counter-clockwise seen from outside the material. The intact object is a
   closed surface over the node vertices. */
enum {
  TOFU_SURFACE_OUTER = 0,    /* part of a tet face on the mesh boundary     */
  TOFU_SURFACE_FRACTURE = 1  /* opened by cut springs                       */
};

typedef struct tofu_surface {
  uint32_t struct_size;
  /* 3*vertex_count doubles, m. The first node_count vertices are the node
     positions (same order as tofu_world_positions), then the midpoint of
     each spring, then its two stubs, then points made for this surface. */
  const double* vertices;
  size_t vertex_count;
  const uint32_t* triangles;      /* 3*triangle_count vertex indices        */
  const uint8_t* triangle_flags;  /* triangle_count: TOFU_SURFACE_*         */
  const uint32_t* triangle_tets;  /* triangle_count: the tet it belongs to  */
  size_t triangle_count;
  size_t outer_triangle_count;
  size_t fracture_triangle_count;
} tofu_surface;

/* Fills *out with pointers into buffers owned by the world, valid until the
   next tofu_world_surface call, tick or destroy of this world. Only for a
   world created with TOFU_FEATURE_RENDER_GEOMETRY (else TOFU_E_STATE). The
   first call sizes the buffers for the worst case: later calls allocate
   nothing. */
TOFU_API tofu_status tofu_world_surface(tofu_world* world, tofu_surface* out);
/* Number of fragments: connected groups of nodes over alive springs (a
   node that lost every spring counts as one). Allocates a scratch array. */
TOFU_API tofu_status tofu_world_fragment_count(const tofu_world* world, size_t* out);
/* The node count of each fragment, largest first. Writes up to capacity
   sizes into sizes (may be NULL when capacity is 0) and sets *count to the
   number of fragments, so a first call with capacity 0 sizes the array.
   Allocates scratch arrays. */
TOFU_API tofu_status tofu_world_fragment_sizes(const tofu_world* world, size_t* sizes, size_t capacity,
                                               size_t* count);

/* How much of the object is still whole: the tets whose six edges are all
   alive ("intact"; the solid model's stress lives in them), how many of
   those are inverted (negative volume now), and the intact tets' volume now
   over their volume at rest (1: the volume is kept). */
typedef struct tofu_tet_stats {
  uint32_t struct_size;
  size_t tet_count;
  size_t intact_count;
  size_t inverted_count;
  double intact_volume_ratio;
} tofu_tet_stats;
TOFU_API tofu_status tofu_world_get_tet_stats(const tofu_world* world, tofu_tet_stats* out);

#ifdef __cplusplus
}
#endif

#endif /* TOFU_TOFU_H */
