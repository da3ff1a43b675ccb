"""Sizing a linear drive ("Auslegung von Antrieben") with the sheet's inverse dynamics.

A vertical axis moves a 12 kg slide 0.4 m up in a trapezoidal velocity profile, driven by a
motor through a ball screw of 10 mm lead. The inverse dynamics F = m a + f_v v + f_c sign(v)
+ g gives the force profile; ``size_drives`` reflects it to the motor (with the rotor
inertia and the screw's efficiency) and checks the peak torque, the RMS (thermal) torque and
the speed; ``choose_motors`` picks the smallest motor of a catalogue that passes.
"""

import numpy as np

from robotik.drives import LinearDrive, Motor, choose_motors
from robotik.trajectories import trapezoidal


def main() -> None:
    mass = 12.0
    axis = LinearDrive(mass=mass, viscous=40.0, coulomb=15.0, weight=mass * 9.81)
    move = trapezoidal(0.0, 0.4, v_max=0.5, a_max=2.0)
    a, v = move.qdd[:, 0], move.qd[:, 0]
    F = axis.force(acceleration=a, velocity=v)
    print(f"Trapezoidal move: 0.4 m in {move.duration:.2f} s, v_max = 0.5 m/s, a_max = 2 m/s^2")
    print(f"  phase boundaries: {np.round(move.breaks, 3).tolist()} s")
    print(f"  peak force      : {np.abs(F).max():8.1f} N  (during acceleration)")
    print(f"  RMS force       : {np.sqrt(np.mean(F ** 2)):8.1f} N  (thermal rating)")
    print(f"  holding force   : {axis.weight:8.1f} N  (at rest: g +- f_c holds)")
    print(f"  peak power F v  : {np.max(F * v):8.1f} W")
    print("  force by term at the end of the acceleration phase:")
    k = np.flatnonzero(a > 0)[-1]
    for label, value in (("m a", mass * a[k]), ("f_v v", axis.viscous * v[k]),
                         ("f_c sign(v)", axis.coulomb * np.sign(v[k])), ("g", axis.weight)):
        print(f"    {label:<12}{value:8.1f} N")

    catalogue = [Motor(0.16, 0.48, 377.0, rotor_inertia=1e-5, name="small"),
                 Motor(0.32, 0.95, 377.0, rotor_inertia=2e-5, name="medium"),
                 Motor(0.64, 1.90, 377.0, rotor_inertia=4e-5, name="large")]
    report = choose_motors(axis, move, catalogue, gear_ratio=2 * np.pi / 0.01, efficiency=0.9)
    print("\nSmallest motor that passes (ball screw, 10 mm lead, efficiency 0.9):")
    print(report)
    print(f"  limited by: {report.limiting[0]}")

    # direct dynamics closes the loop: with this force profile the drive follows the profile
    t = move.t
    result = axis.simulate(lambda s, x_, v_: float(np.interp(s, t, F)), (0.0, move.duration),
                           t_eval=np.linspace(0.0, move.duration, 301))
    print(f"\nsimulated end position with that force: {result.x[-1]:.4f} m")


if __name__ == "__main__":
    main()
