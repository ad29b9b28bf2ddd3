#!/usr/bin/env python3
"""Writes the inputs of `fallrecon diagnose` for the forward-fall study
(issue 8's last step; README.md, "diagnose").

Run from anywhere: `python3 cases/seeds/forward_fall/make_diagnose_inputs.py`.
Plain Python 3. Reads study.json and v0_0_22.json (the experiment's column of
Table 2); writes:

  measured_force.json   section 3's measured force as scalar observations on
                        the `arms` link (both hands): the peak and its rise time
  measured_angles.csv   the experiment's hip and shoulder angles as the paper
                        fitted them (eqs. 29-30 with Table 2's first column,
                        T = 1.00 s, lambda = 1.59 1/s^3, held after T), 100 Hz,
                        from 0 to the case's end less the 50 ms diagnose adds
"""
import json
import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))

# Section 3 gives "about 1510 N" per hand in "about 0.05 s" and no SD.
# sigma: 5 % of the force (the convention of `fallrecon synth` for scalar
# forces, docs/measured-data.md) and 0.01 s for the rise time (the last digit
# printed). The arms link is both arms (README.md, "Body"): the plate's
# average per hand times 2.
FORCE_SIGMA_FRACTION = 0.05
RISE_SIGMA_S = 0.01
# The angles: the paper gives no fit error for eqs. 29-30. 1 deg is assumed;
# the model prescribes these two angles (tracking error under 0.06 deg,
# README.md), so they only carry the data's time span and a held-out part.
ANGLE_SIGMA_DEG = 1.0
RATE_HZ = 100.0
DIAGNOSE_MARGIN_S = 0.05  # diagnose simulates to 50 ms past the last sample (docs/diagnose.md)


def write(name, text):
    with open(os.path.join(HERE, name), "w", encoding="utf-8") as f:
        f.write(text)


def main():
    study = json.load(open(os.path.join(HERE, "study.json"), encoding="utf-8"))
    case = json.load(open(os.path.join(HERE, "v0_0_22.json"), encoding="utf-8"))
    measured = study["measured"]
    both_hands = 2.0 * measured["peak_force_single_hand_N"]
    scalars = {
        "description": "Seed 004 section 3 (Figure 6's description): the force plate's peak, about 1510 N per hand "
                       "(x 2: the arms link is both arms), reached in about 0.05 s; sigma 5 % and 0.01 s (the seed "
                       "gives no SD). make_diagnose_inputs.py",
        "observations": [
            {"name": "peak_force_N:arms", "value": both_hands, "sigma": FORCE_SIGMA_FRACTION * both_hands, "unit": "N"},
            {"name": "peak_force_rise_time_s:arms", "value": measured["rise_time_s"], "sigma": RISE_SIGMA_S, "unit": "s"},
        ]}
    write("measured_force.json", json.dumps(scalars, indent=2) + "\n")

    motions = {e["joint"]: e for e in case["effects"] if e["type"] == "prescribed_joint_motion"}
    hip, shoulder = motions["hip"], motions["shoulder"]
    end = case["simulation"]["max_time_s"] - DIAGNOSE_MARGIN_S

    def law(m, t):
        if t >= m["end_s"]:
            return m["to_deg"][0]
        s = math.sin(m["sine_rate_per_s_n"] * t ** m["sine_exponent"])
        return m["from_deg"][0] + (m["to_deg"][0] - m["from_deg"][0]) * s * s

    lines = ["# Seed 004: the experiment's hip and shoulder angles as the paper fitted them (eqs. 29-30 with",
             "# Table 2's first column: T = 1.00 s, lambda = 1.59 1/s^3; 120 deg held after T), in the body's",
             "# convention (hip/flexion = 180 - theta2, shoulder/flexion = theta3), %g Hz, 0 to %.2f s." % (RATE_HZ, end),
             "# sigma %g deg assumed (no fit error in the seed). make_diagnose_inputs.py" % ANGLE_SIGMA_DEG,
             "time_s,hip.flexion_deg,shoulder.flexion_deg",
             "sigma,%g,%g" % (ANGLE_SIGMA_DEG, ANGLE_SIGMA_DEG)]
    n = int(round(end * RATE_HZ))
    for k in range(n + 1):
        t = k / RATE_HZ
        lines.append("%.2f,%.6f,%.6f" % (t, law(hip, t), law(shoulder, t)))
    write("measured_angles.csv", "\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
