/* tofu-run [options] [scene.json]: runs one scene from start to end and
 * prints a summary (mesh counts, ticks, ticks per second, springs cut,
 * fragments, peak and final force). With no scene it runs the embedded
 * default scene, the paper's cube press (section 3.2), writing under
 * ./tofu-out/. A progress bar on a terminal only. Ctrl-C (SIGINT) or
 * SIGTERM stops the run between ticks with every output closed and written.
 * See docs/scene-format.md.                                               */
#define _POSIX_C_SOURCE 200809L
#include <getopt.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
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
          "  -o, --output DIR      write the outputs under DIR instead of the scene's directory\n"
          "  -s, --set KEY=VALUE   override one scene key, e.g. --set duration=5,\n"
          "                        --set motion.start[1]=0.02 (VALUE is JSON, or a string);\n"
          "                        may be given many times\n"
          "  -q, --quiet           no progress bar\n"
          "      --print-default   print the embedded default scene and exit\n"
          "      --version         print the library's version and exit\n"
          "  -h, --help            this text\n"
          "Ctrl-C stops the run early; the outputs written so far are closed and kept.\n");
}

static volatile sig_atomic_t stop_requested = 0;
static void on_signal(int sig) {
  (void)sig;
  stop_requested = 1;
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
  if (tick >= total || stop_requested) fputc('\n', stderr);
  fflush(stderr);
}

static double norm3(const double* v) { return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

int main(int argc, char** argv) {
  enum { OPT_PRINT_DEFAULT = 256, OPT_VERSION };
  static const struct option options[] = {
      {"output", required_argument, NULL, 'o'},  {"set", required_argument, NULL, 's'},
      {"quiet", no_argument, NULL, 'q'},         {"help", no_argument, NULL, 'h'},
      {"print-default", no_argument, NULL, OPT_PRINT_DEFAULT},
      {"version", no_argument, NULL, OPT_VERSION}, {NULL, 0, NULL, 0}};
  const char* path = NULL;
  const char* out_dir = NULL;
  const char** sets = NULL;
  size_t set_count = 0;
  int quiet = 0, c, rc = 0;
  tofu_scene* scene = NULL;
  tofu_scene_info info;
  tofu_scene_run_def run = tofu_scene_run_def_default();
  tofu_scene_summary sum;
  tofu_status s;
  struct sigaction sa;

  sets = (const char**)calloc((size_t)argc, sizeof *sets);
  if (!sets) {
    fprintf(stderr, "tofu-run: out of memory\n");
    return 1;
  }
  opterr = 0; /* our own messages, below */
  while ((c = getopt_long(argc, argv, ":o:s:qh", options, NULL)) != -1) {
    switch (c) {
      case 'o':
        if (optarg[0] == '-' && optarg[1] != '\0') {
          fprintf(stderr, "tofu-run: -o needs a directory (where the outputs go), got the option %s\n", optarg);
          free(sets);
          return 2;
        }
        out_dir = optarg;
        break;
      case 's':
        if (!strchr(optarg, '=') || optarg[0] == '=') {
          fprintf(stderr, "tofu-run: --set %s: must be KEY=VALUE (e.g. --set duration=5)\n", optarg);
          free(sets);
          return 2;
        }
        sets[set_count++] = optarg;
        break;
      case 'q': quiet = 1; break;
      case 'h': usage(stdout); free(sets); return 0;
      case OPT_PRINT_DEFAULT: fputs(tofu_scene_default_json(), stdout); free(sets); return 0;
      case OPT_VERSION:
        printf("tofu-run, libtofu %u.%u.%u\n", tofu_version() / 10000, tofu_version() / 100 % 100,
               tofu_version() % 100);
        free(sets);
        return 0;
      case ':': {
        const char* what = optopt == 'o' ? "a directory (where the outputs go)"
                         : optopt == 's' ? "KEY=VALUE (the scene key to override)"
                                         : "a value";
        if (optopt)
          fprintf(stderr, "tofu-run: -%c needs %s\n", optopt, what);
        else
          fprintf(stderr, "tofu-run: %s needs %s\n", argv[optind - 1],
                  strstr(argv[optind - 1], "--set") == argv[optind - 1] ? "KEY=VALUE (the scene key to override)"
                                                                        : "a directory (where the outputs go)");
        fputs("(tofu-run --help lists the options)\n", stderr);
        free(sets);
        return 2;
      }
      default:
        if (optopt && optopt < 256)
          fprintf(stderr, "tofu-run: unknown option -%c\n", optopt);
        else
          fprintf(stderr, "tofu-run: unknown option %s\n", argv[optind - 1]);
        fputs("(tofu-run --help lists the options)\n", stderr);
        free(sets);
        return 2;
    }
  }
  if (optind < argc) path = argv[optind++];
  if (optind < argc) {
    fprintf(stderr, "tofu-run: one scene file at a time (also got %s)\n", argv[optind]);
    free(sets);
    return 2;
  }

  s = path ? tofu_scene_load_with(path, sets, set_count, &scene)
           : tofu_scene_parse_with(tofu_scene_default_json(), NULL, sets, set_count, &scene);
  free(sets);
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

  /* Ctrl-C ends the run between ticks, its outputs complete. */
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);
  run.cancel = (const volatile int*)&stop_requested;

  run.output_directory = out_dir;
  /* The default scene still runs on a library built without HDF5 or OSMesa. */
  run.skip_unsupported_outputs = path == NULL;
  if (!quiet && isatty(STDERR_FILENO)) run.progress = progress;
  sum.struct_size = sizeof sum;
  s = tofu_scene_run(scene, &run, &sum);
  if (s != TOFU_OK) {
    fprintf(stderr, "tofu-run: %s: %s\n", tofu_status_string(s), tofu_last_error());
    tofu_scene_destroy(scene);
    return 1;
  }
  if (sum.cancelled) {
    printf("  stopped    by a signal at t = %.3f s (tick %llu of %llu); the outputs are complete to there\n",
           sum.sim_time, (unsigned long long)sum.ticks, (unsigned long long)info.ticks);
    rc = 130;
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
  printf("  force      peak F_b,y %.4f N; peak |F_b| %.4f N, F_b = (%.4f, %.4f, %.4f) N; final F_b = (%.4f, %.4f, %.4f) N\n",
         sum.peak_force_y, norm3(sum.peak_force), sum.peak_force[0], sum.peak_force[1], sum.peak_force[2],
         sum.final_force[0], sum.final_force[1], sum.final_force[2]);
  if (info.has_force_csv || info.has_recording || info.has_pictures)
    printf("  outputs    %llu CSV rows, %llu recorded frames, %llu pictures, %llu movie frames\n",
           (unsigned long long)sum.csv_rows, (unsigned long long)sum.frames_recorded,
           (unsigned long long)sum.pictures_written, (unsigned long long)sum.movie_frames);
  if (sum.recording_skipped) printf("  note       no recording: this libtofu was built without HDF5\n");
  if (sum.pictures_skipped && sum.pictures_written > 0) /* the renderer is there: giflib is not */
    printf("  note       no movie: this libtofu was built without giflib\n");
  else if (sum.pictures_skipped)
    printf("  note       no pictures: this libtofu was built without OSMesa\n");
  if (sum.checkpoint_skipped) printf("  note       no checkpoint: this libtofu was built without HDF5\n");
  tofu_scene_destroy(scene);
  return rc;
}
