/*
 * libtofu recordings and checkpoints (HDF5).
 *
 * A recording (.h5) holds the mesh (/mesh/rest_positions, springs, tets,
 * surface_flags), the world's parameters and the library version as
 * attributes of the root group, and per frame, at a chosen rate of
 * simulated time, /frames/{time, tick, positions, spring_alive,
 * tool_position, tool_orientation, force, force_filtered}: chunked,
 * extendable, compressed datasets, flushed every few frames so a file left
 * by a killed run is readable up to its last flushed frame. An XDMF sidecar
 * (<file>.xmf) lets ParaView open it as an animated tet mesh.
 *
 * A checkpoint holds the whole mutable state of a world (positions,
 * velocities, alive springs, contacts and how each node is held, the tool's
 * pose and target, the force filter's history, the report, the tick guard's
 * energy ledger, the implicit Euler integrator's warm start): a run resumed
 * from it is bit-identical to the run that was not interrupted, the ticks
 * the guard refuses included.
 *
 * Bad files give TOFU_E_IO (cannot be opened or read) or TOFU_E_PARSE
 * (wrong layout, version, shape), never a crash. Optional part: built with
 * libhdf5 (TOFU_WITH_HDF5); without it every call returns TOFU_E_UNSUPPORTED.
 */
#ifndef TOFU_TOFU_IO_H
#define TOFU_TOFU_IO_H

#include <stddef.h>
#include <stdint.h>

#include "tofu.h"

#ifdef __cplusplus
extern "C" {
#endif

/* -------------------------------------------------------------- recording */

typedef struct tofu_recording tofu_recording;

typedef struct tofu_recording_def {
  uint32_t struct_size;
  double rate;           /* frames per simulated second (100); 0: every call */
  uint32_t compression;  /* gzip level 0..9 (4)                          */
  uint32_t flush_every;  /* frames between flushes to disk (10)          */
  int write_xdmf;        /* 1 (default): also write <path>.xmf           */
} tofu_recording_def;

TOFU_API tofu_recording_def tofu_recording_def_default(void);
/* Creates (truncates) the file and writes the mesh and parameters of
   `world`. The world is only read. */
TOFU_API tofu_status tofu_recording_create(const char* path, const tofu_world* world,
                                           const tofu_recording_def* def, tofu_recording** out);
/* Appends the world's current state as a frame when the rate asks for one
   (the first call always does); always when `force` is non-zero.
   *written (may be NULL) says whether a frame was added. */
TOFU_API tofu_status tofu_recording_add_frame(tofu_recording* rec, const tofu_world* world,
                                              int force, int* written);
TOFU_API tofu_status tofu_recording_flush(tofu_recording* rec);
TOFU_API uint64_t tofu_recording_frame_count(const tofu_recording* rec);
/* Stores a text in the recording as the string dataset /metadata/<name>
   (letters, digits, '_', '-', '.'); once per name (TOFU_E_STATE again).
   tofu_scene_run stores the scene it ran as /metadata/scene_json. */
TOFU_API tofu_status tofu_recording_set_text(tofu_recording* rec, const char* name, const char* text);
/* Flushes, writes the XDMF sidecar, closes and frees (NULL is ignored). */
TOFU_API tofu_status tofu_recording_close(tofu_recording* rec);

/* Reading a recording back. */
typedef struct tofu_recording_reader tofu_recording_reader;

typedef struct tofu_recording_info {
  uint32_t struct_size;
  size_t node_count, spring_count, tet_count;
  uint64_t frame_count;
  double rate;               /* frames per simulated second, 0: every call */
  double time_step;          /* tau of the recorded world, s               */
  uint32_t library_version;  /* tofu_version() of the writer               */
  uint32_t format_version;
  uint64_t frames_in_file;   /* frames the file's datasets declare; more
                                than frame_count when the reader stopped
                                at a frame it cannot read intact (a writer
                                killed mid-run): tofu_recording_reader_note */
} tofu_recording_info;

typedef struct tofu_recording_frame {
  uint32_t struct_size;
  double time;               /* s */
  uint64_t tick;
  double* positions;         /* in: 3*node_count doubles, or NULL to skip  */
  uint8_t* spring_alive;     /* in: spring_count bytes, or NULL            */
  double tool_position[3];
  double tool_orientation[4];
  double force[3];           /* N, eq 6 */
  double force_filtered[3];  /* N, eq 7 */
} tofu_recording_frame;

/* A recording whose writer was killed opens with the frames before the
   first one that cannot be read intact (a damaged or missing compressed
   chunk of any series, a frame the datasets were extended for but that was
   never written): frame_count counts them, frames_in_file those declared.
   Only a file whose mesh or layout cannot be read is refused. */
TOFU_API tofu_status tofu_recording_open(const char* path, tofu_recording_reader** out);
/* Where and why the frames stop short of frames_in_file ("frames 80 to 99
   of the 100 the file declares cannot be read intact, ...: cannot read
   /frames/positions"), or "" when every declared frame was read (and for
   NULL). Valid until the reader is closed. */
TOFU_API const char* tofu_recording_reader_note(const tofu_recording_reader* reader);
TOFU_API void tofu_recording_reader_close(tofu_recording_reader* reader);
TOFU_API tofu_status tofu_recording_get_info(const tofu_recording_reader* reader,
                                             tofu_recording_info* out);
/* Any of the arrays may be NULL; sizes are those of get_info. */
TOFU_API tofu_status tofu_recording_read_mesh(const tofu_recording_reader* reader,
                                              double* rest_positions, uint32_t* springs,
                                              uint32_t* tets, uint8_t* surface_flags);
TOFU_API tofu_status tofu_recording_read_frame(const tofu_recording_reader* reader, uint64_t index,
                                               tofu_recording_frame* inout);

/* ------------------------------------------------------------ checkpoints */

/* Writes the world's whole mutable state. */
TOFU_API tofu_status tofu_world_save(const tofu_world* world, const char* path);
/* Restores a checkpoint into `world`, which must have been created from the
   same mesh (counts and rest positions are checked) with the same def, and
   given the same tool (its presence and bounds are checked), as the saved
   one: the mesh and the tool's shape belong to the caller, the state to the
   file. On any failure the world is unchanged. */
TOFU_API tofu_status tofu_world_load(tofu_world* world, const char* path);

#ifdef __cplusplus
}
#endif

#endif /* TOFU_TOFU_IO_H */
