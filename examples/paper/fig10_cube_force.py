#!/usr/bin/env python3
"""Figure 10 (and 9): the 3 cm, 30 g cube pressed to the bottom by the 8 mm
round stick at 1 mm/s with Table 1's parameters (section 3.2). Plots the
downward reaction force over time from the recording; the four pictures."""
import os

import numpy as np

import paper_common as pc


def main():
    args = pc.arguments(__doc__)
    run = pc.Run(args, "paper_cube_press.json")
    fig, ax = pc.plt.subplots(figsize=(6.4, 3.6))
    ax.plot(run.time, run.force[:, 1], color="C1", lw=0.7, alpha=0.6, label="F$_y$, eq 6 (this tick)")
    ax.plot(run.time, run.filtered[:, 1], color="C0", lw=1.4, label="F$_{b,y}$, eq 7 (mean of 5 ticks)")
    touch = 1.0  # the tip starts 1 mm above the top face
    ax.axvline(touch, color="0.5", ls=":", lw=0.8)
    ax.text(touch, 0.55, " tip on\n the top face", fontsize=8, va="top", color="0.4", transform=ax.get_xaxis_transform())
    cut = run.summary["first_cut_time_s"]
    if cut >= 0:
        ax.axvline(cut, color="C3", ls=":", lw=0.8)
        ax.text(cut, 0.4, " first spring cut", fontsize=8, va="top", color="C3", transform=ax.get_xaxis_transform())
    ax.set_xlabel("time (s)  [stick at 1 mm/s: depth = t - 1 mm]")
    ax.set_ylabel("downward reaction force (N)")
    ax.set_title("Figure 10 reproduced: 3 cm, 30 g cube, 8 mm round stick", fontsize=10)
    ax.legend(fontsize=8, loc="lower right")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    pc.save(fig, os.path.join(args.figures, "fig10_cube_force.png"))
    pc.phases(run, os.path.join(args.figures, "fig09_cube_phases.png"),
              "The cube press (figure 9's best parameters = Table 1)", ["(a)", "(b)", "(c)", "(d)"])
    n = pc.numbers_of(run)
    # The trend the paper describes: the force generally increases with depth.
    t, fy = run.time, run.filtered[:, 1]
    n["mean_force_y_by_third_N"] = [round(float(np.mean(fy[(t >= a) & (t < b)])), 4)
                                    for a, b in ((1, 11), (11, 21), (21, 31.01))]
    pc.write_numbers(args, "cube_round", n)


if __name__ == "__main__":
    main()
