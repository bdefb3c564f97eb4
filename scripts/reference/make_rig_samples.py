#!/usr/bin/env python3
"""Writes the CONSTRUCTED sample rig files in calib/tests/data/ (no real Tyto file is shipped).

They imitate the layouts of the Tyto Robotics / RCbenchmark thrust-stand software (log: UTF-8
with BOM, unquoted, trailing comma, units in the column names with U+00B5 'µ' and U+00B7 '·';
database export: every field double-quoted, `Torque (N⋅m)` with U+22C5). The numbers are
made up: a 70 mm EDF-like law T = 1.35e-8·n² kgf with electrical RPM n = 40·(ESC µs − 1000)
+ small deterministic noise (seeded), 5 samples per throttle step. Run from the repository
root: python3 scripts/reference/make_rig_samples.py
"""
import random

random.seed(20111)  # fixed: the files are committed, re-running reproduces them exactly
K_KGF = 1.35e-8
KGF = 9.80665
OUT = "calib/tests/data/"


def steps():
    t = 0.0
    for esc in range(1150, 1951, 100):
        n0 = 40.0 * (esc - 1000)
        for _ in range(5):
            t += 0.25
            n = n0 + random.gauss(0.0, 0.004 * n0)
            thrust = K_KGF * n * n + random.gauss(0.0, 0.004)
            yield t, esc, n, thrust


def tyto_log():
    cols = ["Time (s)", "ESC signal (\u00b5s)", "Servo 1 (\u00b5s)", "AccX (g)", "Torque (N\u00b7m)",
            "Thrust (kgf)", "Voltage (V)", "Current (A)", "Motor Electrical Speed (RPM)",
            "Motor Optical Speed (RPM)", "Electrical Power (W)", "App message"]
    lines = [",".join(cols) + ","]
    for t, esc, n, thrust in steps():
        torque = 0.011 * thrust * KGF * 0.07 / 0.3
        volt = 16.2 - 0.002 * (esc - 1000)
        cur = 0.5 + 60.0 * thrust
        lines.append(f"{t:.2f},{esc},1500,0.012,{torque:.5f},{thrust:.5f},{volt:.3f},{cur:.3f},"
                     f"{n:.0f},,{volt * cur:.2f},,")
    # one row where the stand lost the thrust reading (empty cell): must be skipped, and said so
    lines.insert(7, "1.55,1250,1500,0.012,0.00500,,16.000,12.000,10010,,192.00,,")
    with open(OUT + "tyto_log_kgf.csv", "w", encoding="utf-8", newline="") as f:
        f.write("\ufeff" + "\r\n".join(lines) + "\r\n")


def tyto_log_two_speeds():
    cols = ["Time (s)", "ESC signal (\u00b5s)", "Torque (N\u00b7m)", "Thrust (N)",
            "Motor Electrical Speed (RPM)", "Motor Optical Speed (RPM)"]
    lines = [",".join(cols) + ","]
    for t, esc, n, thrust in steps():
        optical = n * (1.0 + random.gauss(0.0, 0.002))
        lines.append(f"{t:.2f},{esc},{0.01 * thrust:.5f},{thrust * KGF:.5f},{n:.0f},{optical:.0f},")
    with open(OUT + "tyto_log_two_speeds_n.csv", "w", encoding="utf-8", newline="") as f:
        f.write("\ufeff" + "\r\n".join(lines) + "\r\n")


def tyto_database():
    cols = ["Time (s)", "ESC signal (\u00b5s)", "Thrust (N)", "Torque (N\u22c5m)", "Rotation speed (rpm)",
            "Voltage (V)", "Current (A)"]
    lines = [",".join(f'"{c}"' for c in cols)]
    for t, esc, n, thrust in steps():
        vals = [f"{t:.2f}", f"{esc}", f"{thrust * KGF:.5f}", f"{0.01 * thrust:.5f}", f"{n:.0f}",
                "16.1", f"{0.5 + 60.0 * thrust:.3f}"]
        lines.append(",".join(f'"{v}"' for v in vals))
    with open(OUT + "tyto_database_export.csv", "w", encoding="utf-8", newline="") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    tyto_log()
    tyto_log_two_speeds()
    tyto_database()
