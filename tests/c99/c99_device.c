/* The device headers from plain C99 (-pedantic): open the simulated device,
   read the press, write a force, list the plugins. */
#include <stdio.h>
#include <string.h>

#include "tofu/tofu_device.h"
#include "tofu/tofu_plugin.h"

#define EXPECT(cond)                                                        \
  do {                                                                      \
    if (!(cond)) {                                                          \
      fprintf(stderr, "%s:%d: %s failed (%s)\n", __FILE__, __LINE__, #cond, \
              tofu_last_error());                                           \
      return 1;                                                             \
    }                                                                       \
  } while (0)

int main(void) {
  tofu_device* dev = NULL;
  tofu_device_state state;
  tofu_device_stats stats;
  tofu_device_plugin_desc list[16];
  size_t count = 0;
  const double force[3] = {0.0, 0.5, 0.0};
  int i;

  EXPECT(tofu_device_open("simulated", "{\"press\": {\"start\": [0, 0.031, 0]}}", &dev) == TOFU_OK);
  EXPECT(strcmp(tofu_device_name(dev), "simulated") == 0);
  EXPECT(tofu_device_start(dev) == TOFU_OK);
  memset(&state, 0, sizeof state);
  state.struct_size = sizeof state;
  for (i = 0; i <= 1000; ++i) EXPECT(tofu_device_read_state(dev, &state) == TOFU_OK);
  EXPECT(state.position[1] > 0.02999 && state.position[1] < 0.03001); /* 1 s at 1 mm/s */
  EXPECT(tofu_device_write_force(dev, force) == TOFU_OK);
  stats.struct_size = sizeof stats;
  EXPECT(tofu_device_get_stats(dev, &stats) == TOFU_OK);
  /* The ramp on at open: 3.3 N / 20 per write, so 0.5 N arrives as 0.165. */
  EXPECT(stats.writes == 1 && stats.last_force_sent[1] > 0.16499 && stats.last_force_sent[1] < 0.16501);
  EXPECT(stats.rate_limited_forces == 1);
  tofu_device_close(dev);

  list[0].struct_size = sizeof list[0]; /* the array's stride */
  EXPECT(tofu_device_list(list, 16, &count) == TOFU_OK);
  EXPECT(count >= 1);
  EXPECT(TOFU_PLUGIN_ABI_VERSION >> 16 == TOFU_PLUGIN_ABI_MAJOR);
  printf("c99 device API: OK, %u plugins found\n", (unsigned)count);
  return 0;
}
