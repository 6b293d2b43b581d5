#!/usr/bin/env python3
"""The paper's three sticks (section 3.1: round 8 mm, square 6 x 6 mm,
diagonal 3 x 10 mm, all 5 cm) pressed into the same 3 cm cube at 1 mm/s:
the last picture of each side by side, and their downward forces."""
import os

import paper_common as pc


def main():
    args = pc.arguments(__doc__)
    runs = [("round", pc.Run(args, "paper_cube_press.json")),
            ("square", pc.Run(args, "cube_square_stick.json")),
            ("diagonal", pc.Run(args, "cube_diagonal_stick.json"))]
    fig = pc.plt.figure(figsize=(10, 6))
    grid = fig.add_gridspec(2, 3, height_ratios=[1, 1])
    for i, (name, run) in enumerate(runs):
        ax = fig.add_subplot(grid[0, i])
        file, t = run.pictures[2]  # half way down
        ax.imshow(pc.mpimg.imread(file))
        ax.set_title("%s stick, t = %.0f s" % (name, t), fontsize=9)
        ax.axis("off")
    ax = fig.add_subplot(grid[1, :])
    for i, (name, run) in enumerate(runs):
        ax.plot(run.time, run.filtered[:, 1], color="C%d" % i, lw=1.2,
                label="%s: %d springs cut" % (name, run.summary["springs_cut"]))
    ax.set_xlabel("time (s)")
    ax.set_ylabel("downward force F$_{b,y}$ (N)")
    ax.legend(fontsize=8, loc="upper left")
    ax.grid(alpha=0.3)
    fig.suptitle("The three sticks on the 3 cm, 30 g cube, 1 mm/s", fontsize=10)
    fig.tight_layout()
    pc.save(fig, os.path.join(args.figures, "sticks_side_by_side.png"))
    for name, run in runs[1:]:
        pc.write_numbers(args, "cube_" + name, pc.numbers_of(run))


if __name__ == "__main__":
    main()
