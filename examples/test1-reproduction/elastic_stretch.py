#!/usr/bin/python3
"""Where an elastic disc stretches most across its loaded diameter.

Hondros' solution (Hondros 1959; Wang et al. 2004 for the flattened disc) of a
disc loaded by a uniform pressure over two opposite arcs of angle 2 alpha gives,
on the loaded diameter at rho = |x| / R, the stress across the axis
sigma_theta (tension positive) and along it sigma_r, both in units of 2 p / pi:

    A = (1 - rho^2) sin(2 alpha) / (1 - 2 rho^2 cos(2 alpha) + rho^4)
    B = atan((1 + rho^2) / (1 - rho^2) tan(alpha))
    sigma_theta = A - B,   sigma_r = -(A + B).

A bond across the axis breaks by stretch, and the plane-stress stretch across
the axis is (sigma_theta - nu sigma_r) / E: the compression along the axis,
which grows towards the faces, adds to it through Poisson's ratio. So where a
bonded-particle disc starts to split is where this stretch peaks, not where
sigma_theta does (sigma_theta peaks at the centre for every alpha).

Usage: elastic_stretch.py [--nu 0.2,0.25,0.3] [--angles 0,10,20,30,40,50]
Prints, for each Poisson's ratio and loading angle 2 alpha, where the stretch
peaks (rho), how far it stands above the centre's, and its profile.
"""
import argparse

import numpy as np


def hondros_axis(rho, alpha):
    """sigma_theta, sigma_r on the loaded diameter, in units of 2 p / pi."""
    q = rho * rho
    a = (1 - q) * np.sin(2 * alpha) / (1 - 2 * q * np.cos(2 * alpha) + q * q)
    b = np.arctan((1 + q) / (1 - q) * np.tan(alpha))
    return a - b, -(a + b)


def point_load_axis(rho):
    """The line-loaded disc's limit (alpha -> 0), per unit 2 P / (pi D t)."""
    return np.ones_like(rho), -(4 / (1 - rho * rho) - 1)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--nu", default="0.2,0.25,0.3")
    parser.add_argument("--angles", default="0,10,20,30,40,50", help="loading angles 2 alpha, degrees")
    args = parser.parse_args()
    rho = np.linspace(0, 0.95, 96)
    print("2alpha[deg]  nu    stretch peak at rho  peak/centre  stretch/centre at rho = 0.25 0.5 0.75")
    for nu in (float(v) for v in args.nu.split(",")):
        for deg in (float(v) for v in args.angles.split(",")):
            if deg == 0:
                s_theta, s_r = point_load_axis(rho)
            else:
                s_theta, s_r = hondros_axis(rho, np.radians(deg / 2))
            stretch = s_theta - nu * s_r
            peak = int(np.argmax(stretch))
            profile = " ".join(f"{np.interp(r, rho, stretch) / stretch[0]:.3f}" for r in (0.25, 0.5, 0.75))
            print(f"{deg:10.0f}  {nu:4.2f}  {rho[peak]:19.2f}  {stretch[peak] / stretch[0]:11.3f}  {profile}")


if __name__ == "__main__":
    main()
