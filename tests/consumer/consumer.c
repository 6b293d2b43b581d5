/* The smallest outside user of an installed libtofu. */
#include <stdio.h>

#include <tofu/tofu.h>

int main(void) {
  tofu_mesh_def def = tofu_mesh_def_default();
  tofu_mesh* mesh = NULL;
  if (tofu_version() != TOFU_VERSION) return 1;
  def.spacing = 0.01;
  if (tofu_mesh_build(&def, &mesh) != TOFU_OK) {
    fprintf(stderr, "%s\n", tofu_last_error());
    return 1;
  }
  tofu_mesh_destroy(mesh);
  return 0;
}
