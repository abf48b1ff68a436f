"""Make docs/figures/plant_standing.png (run: python docs/figures/plant_make_figures.py).

Left: 5 s of standing at 1 ms under a joint PD (Kp 1e4 N·m/rad, Kd 100 N·m·s/rad):
Σ F_z / (m g) and |ZMP − CoM projection|. Right: the same start with zero torques: pelvis
height and the `fallen` flag.
"""

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from plant_fmu.plant import ExoPlant


def main() -> None:
    plant = ExoPlant()
    q0 = np.array(plant.params.q0)
    weight = plant.total_mass * plant.gravity
    t, ratio, err = [], [], []
    for _ in range(5000):
        y = plant.output_vector()
        plant.set_torques(1e4 * (q0 - y[0:10]) - 100.0 * y[10:20])
        plant.advance(1e-3)
        o = plant.outputs()
        t.append(plant.time)
        ratio.append((o.F_z_right + o.F_z_left) / weight)
        err.append(np.linalg.norm(o.zmp - o.com[:2]) * 1e3)
    fall = ExoPlant()
    tf, zf, ff = [], [], []
    for _ in range(1500):
        fall.advance(1e-3)
        tf.append(fall.time)
        zf.append(fall.outputs().pelvis_pos[2])
        ff.append(fall.output_flags()[2])
    fig, ax = plt.subplots(1, 2, figsize=(9, 3.2))
    ax[0].plot(t, ratio, label="Σ F_z / (m g)")
    ax[0].set_ylim(0.9, 1.1)
    ax[0].set_xlabel("t [s]")
    a2 = ax[0].twinx()
    a2.semilogy(t, np.maximum(err, 1e-9), color="C1", label="|ZMP − CoM_xy| [mm]")
    a2.axhline(1.0, color="C1", ls=":")
    ax[0].set_title("standing, joint PD, 1 ms")
    ax[0].legend(loc="upper left", fontsize=8)
    a2.legend(loc="upper right", fontsize=8)
    ax[1].plot(tf, zf, label="pelvis z [m]")
    ax[1].plot(tf, np.array(ff, dtype=float) * 0.2, label="fallen (×0.2)")
    ax[1].set_xlabel("t [s]")
    ax[1].set_title("zero torques")
    ax[1].legend(fontsize=8)
    fig.tight_layout()
    out = Path(__file__).with_name("plant_standing.png")
    fig.savefig(out, dpi=90)
    print(out)


if __name__ == "__main__":
    main()
