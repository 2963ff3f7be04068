#!/usr/bin/env python3
"""A data set tadds did not generate: an aircraft on a rate table in a lab (fixed position, turning
at a constant rate about a fixed axis tilted from the vertical), its reference INS (the MINS) at the
centre and one SIMU mounted on it, written as the CSV files `tadds align --offline` reads. Written
from closed forms with numpy only (no code of tadds): the SIMU's angle and velocity increments are
the exact integrals of its body rate and specific force over each sample interval, plus white
noise and constant biases of a stated grade. The tilted axis moves the vertical through the SIMU's
axes, which makes every axis of the mounting observable.

usage: turntable_flight.py OUT_DIR
writes OUT_DIR/mins.csv, OUT_DIR/simu.csv and OUT_DIR/truth.txt (the mounting misalignment, for the
test's check only; the aligner never reads it).
"""
import os
import sys

import numpy as np

OMEGA_E = 7.292115e-5  # WGS-84 earth rate [rad/s]
A, E2 = 6378137.0, 6.69437999014e-3
LAT, LON, H = np.radians(34.0), np.radians(108.9), 400.0
AXIS_N = np.array([0.5, 0.0, 0.8]) / np.linalg.norm([0.5, 0.0, 0.8])  # the table's axis in NED
RATE = np.radians(10.0)  # table rate [rad/s]
T_END = 120.0
NAV_HZ, IMU_HZ = 100, 200
ZETA = np.radians([0.4, -0.3, 0.7])  # true mounting misalignment (SIMU axes) [rad]
MOUNT_YAW = np.radians(90.0)         # nominal mounting: SIMU turned 90° in yaw
ACC_BIAS = np.array([80e-6, -60e-6, 40e-6]) * 9.80665   # [m/s^2]
GYRO_BIAS = np.radians([0.4, -0.3, 0.2]) / 3600.0       # [rad/s]
ACC_NOISE = 50e-6 * 9.80665                             # [m/s^2/sqrt(Hz)]
GYRO_NOISE = np.radians(1.8) / 3600.0                   # [rad/s/sqrt(Hz)]


def gravity(lat, h):
    """Normal gravity (Somigliana, WGS-84) with the free-air height term, down [m/s^2]."""
    s2 = np.sin(lat) ** 2
    g0 = 9.7803253359 * (1 + 0.00193185265241 * s2) / np.sqrt(1 - E2 * s2)
    return g0 * (1 - 2 * h / A * (1 + 0.00335281 + 0.00344978 * (1 - 2 * s2)) + 3 * h * h / A / A)


def skew(v):
    return np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])


def rotvec(v):
    a = np.linalg.norm(v)
    k = skew(v / a)
    return np.eye(3) + np.sin(a) * k + (1 - np.cos(a)) * k @ k


def rz(psi):
    c, s = np.cos(psi), np.sin(psi)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


K = skew(AXIS_N)


def int_r_minus(t0, t1):
    """Exact integral over [t0, t1] of R_u(-RATE t) = I - sin(wt) K + (1 - cos(wt)) K^2."""
    w = RATE
    return ((t1 - t0) * np.eye(3) + (np.cos(w * t1) - np.cos(w * t0)) / w * K
            + ((t1 - t0) - (np.sin(w * t1) - np.sin(w * t0)) / w) * K @ K)


def main(out):
    os.makedirs(out, exist_ok=True)
    rng = np.random.default_rng(20261218)
    g = gravity(LAT, H)
    w_ie_n = OMEGA_E * np.array([np.cos(LAT), 0.0, -np.sin(LAT)])
    f_n = np.array([0.0, 0.0, -g])  # at rest: the specific force is straight up
    # C_an(t) = R_u(RATE t) (body a = NED at t = 0), so C_na(t) = R_u(-RATE t); the body rate is
    # w_ia_a = C_na (w_ie_n + RATE u) = C_na w_ie_n + RATE u (u is the axis: R_u(-wt) u = u).
    c_ab = rotvec(ZETA) @ rz(MOUNT_YAW).T  # true C_ab = exp([zeta x]) C_ab_nominal

    with open(os.path.join(out, "mins.csv"), "w") as f:
        f.write("# turntable_flight.py: an error-free reference INS at rest on a rate table\n")
        f.write("t_s,lat_rad,lon_rad,h_m,vn_mps,ve_mps,vd_mps,qw_an,qx_an,qy_an,qz_an,"
                "wx_ia_a_radps,wy_ia_a_radps,wz_ia_a_radps,fx_a_mps2,fy_a_mps2,fz_a_mps2\n")
        for k in range(int(T_END * NAV_HZ) + 1):
            t = k / NAV_HZ
            th = RATE * t
            q = np.concatenate(([np.cos(th / 2)], AXIS_N * np.sin(th / 2)))
            c_na = rotvec(-th * AXIS_N) if th > 0 else np.eye(3)
            w = c_na @ w_ie_n + RATE * AXIS_N
            fa = c_na @ f_n
            f.write("%.6f,%.17g,%.17g,%.17g,0,0,0,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n"
                    % (t, LAT, LON, H, *q, *w, *fa))

    dt = 1.0 / IMU_HZ
    with open(os.path.join(out, "simu.csv"), "w") as f:
        f.write("# turntable_flight.py: the SIMU's increments over each interval, stamped with its end\n")
        f.write("t_s,dt_s,dtheta_x_rad,dtheta_y_rad,dtheta_z_rad,dv_x_mps,dv_y_mps,dv_z_mps\n")
        for k in range(1, int(T_END * IMU_HZ) + 1):
            t0, t1 = (k - 1) * dt, k * dt
            m = int_r_minus(t0, t1)
            dth_a = m @ w_ie_n + RATE * AXIS_N * dt
            dv_a = m @ f_n
            dth = c_ab @ dth_a + GYRO_BIAS * dt + GYRO_NOISE * np.sqrt(dt) * rng.standard_normal(3)
            dv = c_ab @ dv_a + ACC_BIAS * dt + ACC_NOISE * np.sqrt(dt) * rng.standard_normal(3)
            f.write("%.6f,%.6f,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n" % (t1, dt, *dth, *dv))

    with open(os.path.join(out, "truth.txt"), "w") as f:
        f.write("%.17g %.17g %.17g\n" % tuple(ZETA))


if __name__ == "__main__":
    main(sys.argv[1])
