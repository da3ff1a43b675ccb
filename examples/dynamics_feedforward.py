"""Feed-forward compensation of the dynamic forces ("Regelung mit Kompensation der
dynamischen Kraefte") on the sheet's 1-DOF drive.

A PD position controller alone lags behind a moving reference: it needs an error to produce
the force for acceleration, friction and weight. Adding the inverse dynamics of the
reference, F_ff = m a_ref + f_v v_ref + f_c sign(v_ref) + g, supplies that force in advance,
so the controller only corrects the remaining deviations. The feed-forward here uses an
identified model that is deliberately off (10 % mass, 25 % friction) to show that even an
imperfect model removes most of the error.
"""

import numpy as np

from robotik.control import pd, pid_feedforward
from robotik.drives import LinearDrive
from robotik.trajectories import quintic


def main() -> None:
    drive = LinearDrive(mass=5.0, viscous=20.0, coulomb=8.0, weight=5.0 * 9.81)
    model = LinearDrive(mass=4.5, viscous=15.0, coulomb=6.0, weight=5.0 * 9.81)  # identified
    up, down = quintic(0.0, 0.2, 1.0), quintic(0.2, 0.0, 1.0)
    reference = up.then(down).then(up).then(down)            # 0.2 m up and down, twice
    kp, kd = 4000.0, 150.0
    controllers = {
        "PD only": pd(reference, kp, kd),
        "PD + feed-forward": pid_feedforward(drive, reference, kp, 0.0, kd, model=model),
    }
    t_eval = np.linspace(0.0, reference.duration, 801)
    x_ref = reference.sample(t_eval)[0][:, 0]
    print(f"PD tracking of {reference.duration:.0f} s of quintic moves (0.2 m up and down) "
          "with a 5 kg vertical drive")
    for label, controller in controllers.items():
        res = drive.simulate(controller, (0.0, reference.duration), t_eval=t_eval)
        err = np.abs(res.x - x_ref)
        print(f"  {label:<18} max error {1000 * err.max():6.2f} mm, "
              f"RMS error {1000 * np.sqrt(np.mean(err ** 2)):6.2f} mm, "
              f"{len(res.switches)} stick/slip switches")


if __name__ == "__main__":
    main()
