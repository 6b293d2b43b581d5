/* tofu-run [scene.json]: runs one scene from start to end and prints a
 * summary (mesh counts, ticks, ticks per second, springs cut, fragments,
 * peak and final force). With no argument it runs the embedded default
 * scene, the paper's cube press (section 3.2), writing under ./tofu-out/.
 * A progress bar on a terminal only. See docs/scene-format.md.            */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "tofu/tofu.h"
#include "tofu/tofu_scene.h"

static void usage(FILE* f) {
  fprintf(f,
          "usage: tofu-run [options] [scene.json]\n"
          "  Runs a libtofu scene and prints a summary. Without a scene file, runs the\n"
          "  paper's cube press (3 cm, 30 g cube; 8 mm round stick at 1 mm/s; Table 1).\n"
          "options:\n"
          "  -o DIR        write the outputs under DIR instead of the scene's directory\n"
          "  -q            no progress bar\n"
          "  --print-default   print the embedded default scene and exit\n"
          "  -h, --help    this text\n");
}

static void progress(void* user, uint64_t tick, uint64_t total, double sim_time, double tps) {
  const int width = 30;
  const double frac = total ? (double)tick / (double)total : 1.0;
  const int filled = (int)(frac * width + 0.5);
  char bar[64];
  int i;
  (void)user;
  for (i = 0; i < width; ++i) bar[i] = i < filled ? '#' : '.';
  bar[width] = '\0';
  fprintf(stderr, "\r  [%s] %5.1f%%  t = %7.3f s  %8.0f ticks/s", bar, 100.0 * frac, sim_time, tps);
  if (tick >= total) fputc('\n', stderr);
  fflush(stderr);
}

int main(int argc, char** argv) {
  const char* path = NULL;
  const char* out_dir = NULL;
  int quiet = 0, i;
  tofu_scene* scene = NULL;
  tofu_scene_info info;
  tofu_scene_run_def run = tofu_scene_run_def_default();
  tofu_scene_summary sum;
  tofu_status s;

  for (i = 1; i < argc; ++i) {
    if (!strcmp(argv[i], "-h") || !strcmp(argv[i], "--help")) {
      usage(stdout);
      return 0;
    } else if (!strcmp(argv[i], "--print-default")) {
      fputs(tofu_scene_default_json(), stdout);
      return 0;
    } else if (!strcmp(argv[i], "-q")) {
      quiet = 1;
    } else if (!strcmp(argv[i], "-o")) {
      if (++i >= argc) {
        usage(stderr);
        return 2;
      }
      out_dir = argv[i];
    } else if (argv[i][0] == '-' && argv[i][1] != '\0') {
      fprintf(stderr, "tofu-run: unknown option %s\n", argv[i]);
      usage(stderr);
      return 2;
    } else if (!path) {
      path = argv[i];
    } else {
      fprintf(stderr, "tofu-run: one scene file at a time\n");
      return 2;
    }
  }

  s = path ? tofu_scene_load(path, &scene) : tofu_scene_parse(tofu_scene_default_json(), NULL, &scene);
  if (s != TOFU_OK) {
    fprintf(stderr, "tofu-run: %s: %s\n", tofu_status_string(s), tofu_last_error());
    return 1;
  }
  info.struct_size = sizeof info;
  tofu_scene_get_info(scene, &info);
  printf("libtofu %u.%u.%u  scene: %s\n", tofu_version() / 10000, tofu_version() / 100 % 100,
         tofu_version() % 100, info.name);
  printf("  %.1f s simulated in %llu ticks of %g ms; outputs in %s/\n", info.duration,
         (unsigned long long)info.ticks, info.world.time_step * 1e3, out_dir ? out_dir : info.output_directory);
  fflush(stdout);

  run.output_directory = out_dir;
  /* The default scene still runs on a library built without HDF5 or OSMesa. */
  run.skip_unsupported_outputs = path == NULL;
  if (!quiet && isatty(STDERR_FILENO)) run.progress = progress;
  s = tofu_scene_run(scene, &run, &sum);
  if (s != TOFU_OK) {
    fprintf(stderr, "tofu-run: %s: %s\n", tofu_status_string(s), tofu_last_error());
    tofu_scene_destroy(scene);
    return 1;
  }
  printf("  mesh       %zu nodes (%zu surface, %zu inner), %zu springs, %zu tets\n", sum.node_count,
         sum.surface_node_count, sum.node_count - sum.surface_node_count, sum.spring_count, sum.tet_count);
  printf("  run        %llu ticks (%.2f s simulated) in %.2f s: %.0f ticks/s\n", (unsigned long long)sum.ticks,
         sum.sim_time, sum.wall_seconds, sum.ticks_per_second);
  if (sum.first_cut_time >= 0)
    printf("  cutting    %zu of %zu springs cut, the first at t = %.3f s; %zu fragment%s\n", sum.springs_cut,
           sum.spring_count, sum.first_cut_time, sum.fragments, sum.fragments == 1 ? "" : "s");
  else
    printf("  cutting    no spring cut; %zu fragment%s\n", sum.fragments, sum.fragments == 1 ? "" : "s");
  printf("  force      peak F_b,y %.4f N; peak |F_b| %.4f N at (%.4f, %.4f, %.4f); final (%.4f, %.4f, %.4f) N\n",
         sum.peak_force_y,
         sqrt(sum.peak_force[0] * sum.peak_force[0] + sum.peak_force[1] * sum.peak_force[1] +
              sum.peak_force[2] * sum.peak_force[2]),
         sum.peak_force[0], sum.peak_force[1], sum.peak_force[2], sum.final_force[0], sum.final_force[1],
         sum.final_force[2]);
  if (info.has_force_csv || info.has_recording || info.has_pictures)
    printf("  outputs    %llu CSV rows, %llu recorded frames, %llu pictures\n", (unsigned long long)sum.csv_rows,
           (unsigned long long)sum.frames_recorded, (unsigned long long)sum.pictures_written);
  if (sum.recording_skipped) printf("  note       no recording: this libtofu was built without HDF5\n");
  if (sum.pictures_skipped) printf("  note       no pictures: this libtofu was built without OSMesa\n");
  if (sum.checkpoint_skipped) printf("  note       no checkpoint: this libtofu was built without HDF5\n");
  tofu_scene_destroy(scene);
  return 0;
}
