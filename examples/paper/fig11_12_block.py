#!/usr/bin/env python3
"""Figures 11 and 12: the 3 x 3 x 1 cm, 11 g block pressed through its
centre by the 8 mm round stick (section 3.3): four phases of destruction,
and the reaction force along X, Y and Z over time (Y up here; the paper's
figure 12 has Y pointing down, and so does this plot's downward force)."""
import os

import paper_common as pc


def main():
    args = pc.arguments(__doc__)
    run = pc.Run(args, "paper_block_press.json")
    pc.phases(run, os.path.join(args.figures, "fig11_block_phases.png"),
              "Figure 11 reproduced: 3 x 3 x 1 cm, 11 g block", ["(a) initial", "(b) pressing", "(c) half way", "(d) bottom"])
    fig, ax = pc.plt.subplots(figsize=(6.4, 3.6))
    f = run.filtered
    # The paper's axes: X left-right, Y downward, Z forward-back; line styles as there.
    ax.plot(run.time, f[:, 0], color="k", ls=(0, (1, 3)), lw=1.0, label="X (left-right)")
    ax.plot(run.time, f[:, 1], color="k", ls="-", lw=1.2, label="Y (downward)")
    ax.plot(run.time, f[:, 2], color="k", ls=(0, (1, 1)), lw=1.0, label="Z (forward-back)")
    ax.set_xlabel("time (s)  [stick at 1 mm/s from 1 mm above the top]")
    ax.set_ylabel("reaction force F$_b$ (N)")
    ax.set_title("Figure 12 reproduced: force along three directions, block", fontsize=10)
    ax.legend(fontsize=8, loc="upper left")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    pc.save(fig, os.path.join(args.figures, "fig12_block_force_xyz.png"))
    n = pc.numbers_of(run)
    n["max_abs_force_xz_N"] = round(float(abs(f[:, [0, 2]]).max()), 4)
    pc.write_numbers(args, "block", n)


if __name__ == "__main__":
    main()
