"""teach: the IRB 1100 teach pendant with joint 5 dragged close to the wrist singularity."""

import numpy as np

from robotik.models import irb1100
from robotik.plotting import teach


def make_figure():
    pendant = teach(irb1100(), np.deg2rad([20.0, 25.0, -15.0, 30.0, 50.0, 0.0]))
    pendant.sliders[4].set_val(2.0)  # joint 5 at 2 deg: the arm turns red
    pendant.sliders[2].set_val(70.0)  # joint 3 beyond its range: its slider turns red
    return pendant.figure


if __name__ == "__main__":
    make_figure().savefig("fig_plotting_teach.png")
