// The step report's stage times (tofu_step_report.time_*): filled by every
// tick, for both models, finite and not negative, and the substeps (the
// largest stage of a press) take some time. No bound on how much: that
// depends on the machine (bench/ measures it).
#include <cmath>

#include "test_helpers.h"

namespace {

void expect_stage_times(const tofu_world_def& def) {
  tofu_mesh_def md = tofu_mesh_def_default();
  md.size[0] = md.size[1] = md.size[2] = 0.015;
  MeshPtr mesh = build_mesh(md);
  WorldPtr w = make_world(mesh.get(), def);
  EXPECT_EQ(report_of(w.get()).time_substeps, 0.0);  // before the first tick
  const tofu_tool_def stick = tofu_tool_round_stick();
  ASSERT_EQ(tofu_world_set_tool(w.get(), &stick), TOFU_OK);
  for (int t = 0; t < 20; ++t) {
    const double p[3] = {0, 0.0151 - 1e-4 * t, 0};
    ASSERT_EQ(tofu_world_set_tool_pose(w.get(), p, nullptr), TOFU_OK);
    ASSERT_EQ(tofu_world_step(w.get(), 1), TOFU_OK) << tofu_last_error();
    const tofu_step_report r = report_of(w.get());
    for (double s : {r.time_contacts, r.time_substeps, r.time_closing_pass, r.time_guard}) {
      EXPECT_TRUE(std::isfinite(s));
      EXPECT_GE(s, 0.0);
    }
    EXPECT_GT(r.time_substeps, 0.0);
  }
}

TEST(StepProfile, EveryTickTimesItsStagesOnThePaperModel) { expect_stage_times(tofu_world_def_paper()); }
TEST(StepProfile, EveryTickTimesItsStagesOnTheSolidModel) { expect_stage_times(tofu_world_def_default()); }

}  // namespace
