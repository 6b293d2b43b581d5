#!/usr/bin/env python3
"""Figure 13: the 2 cm-radius, 36 g tofu globe pressed through its centre by
a round stick of 8 mm diameter and 10 cm length (section 3.3): four phases,
and its downward force for comparison with the cube's."""
import os

import paper_common as pc


def main():
    args = pc.arguments(__doc__)
    run = pc.Run(args, "paper_sphere_press.json")
    pc.phases(run, os.path.join(args.figures, "fig13_sphere_phases.png"),
              "Figure 13 reproduced: 2 cm-radius, 36 g sphere", ["(a)", "(b)", "(c)", "(d)"])
    fig, ax = pc.plt.subplots(figsize=(6.4, 3.2))
    ax.plot(run.time, run.filtered[:, 1], color="C2", lw=1.3, label="F$_{b,y}$ (eq 7)")
    ax.set_xlabel("time (s)  [stick at 1 mm/s from 1 mm above the top]")
    ax.set_ylabel("downward force (N)")
    ax.set_title("The sphere's downward reaction force", fontsize=10)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    pc.save(fig, os.path.join(args.figures, "fig13_sphere_force.png"))
    pc.write_numbers(args, "sphere", pc.numbers_of(run))


if __name__ == "__main__":
    main()
