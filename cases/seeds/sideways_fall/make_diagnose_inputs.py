#!/usr/bin/env python3
"""Writes the inputs of `fallrecon diagnose` for the sideways-fall study
(issue 8's last step; README.md, "diagnose").

Run after make_sideways_fall.py: `python3 cases/seeds/sideways_fall/make_diagnose_inputs.py`.
Plain Python 3. Reads study.json, subject_s.json, subject_s.body.json and
subject_s.measured.csv; writes, per subject s = 1, 2, 3:

  subject_s.generic_tissue.body.json  the subject's body without Table 2's hip
                                      tissue (the trunk has no `contact`, as
                                      every segment of the android: docs/android.md)
  subject_s.generic_tissue.json       the passive case on that body, the pad
                                      with the engine's default surface
                                      material (docs/case.md: 2e5 N/m, 2e3 N s/m),
                                      friction 0 as in subject_s.json
  subject_s.diagnose_angles.csv       subject_s.measured.csv with a sigma row
  subject_s.peak_force.json           Table 3's measured peak impact force as a
                                      scalar observation on the trunk
"""
import json
import os

HERE = os.path.dirname(os.path.abspath(__file__))
SUBJECTS = (1, 2, 3)

# The engine's default surface material (docs/case.md, "material"): what a
# case gets when it says nothing; the baseline's hip impact therefore has a
# generic compliance, not Table 2's K.
DEFAULT_SURFACE_STIFFNESS_N_PER_M = 2.0e5
DEFAULT_SURFACE_DAMPING_N_S_PER_M = 2.0e3

# Seed 001 gives no SD for the angles or the force. Angle sigma: Table 2's
# initial angles and Appendix B's polynomials at t = 0 are two of the paper's
# readings of the same angles; they differ by up to 1.5 deg (subject 1's alpha
# excepted, 3.3 deg: README.md, "Initial state"). Force sigma: 5 % of the
# value, the convention of `fallrecon synth` for scalar forces
# (docs/measured-data.md), of the order of 001's own model errors (6-11 %).
ANGLE_SIGMA_DEG = 1.5
FORCE_SIGMA_FRACTION = 0.05


def write(name, text):
    with open(os.path.join(HERE, name), "w", encoding="utf-8") as f:
        f.write(text)


def main():
    study = json.load(open(os.path.join(HERE, "study.json"), encoding="utf-8"))
    for s in SUBJECTS:
        key = f"subject_{s}"
        body = json.load(open(os.path.join(HERE, f"{key}.body.json"), encoding="utf-8"))
        body["name"] = body["name"] + "_generic_tissue"
        for segment in body["segments"]:
            segment.pop("contact", None)
        write(f"{key}.generic_tissue.body.json", json.dumps(body, indent=2) + "\n")

        case = json.load(open(os.path.join(HERE, f"{key}.json"), encoding="utf-8"))
        case["name"] = case["name"] + "_generic_tissue"
        case["description"] = (
            f"Seed 001 subject {s}, the passive baseline of `fallrecon diagnose`: subject_{s}.json without Table 2's "
            "hip tissue (no trunk soft tissue, as the android), the pad with the engine's default material. "
            "cases/seeds/sideways_fall/README.md, diagnose")
        case["body"] = {"file": f"{key}.generic_tissue.body.json"}
        for surface in case["scene"]["surfaces"]:
            surface["material"]["stiffness_N_per_m"] = DEFAULT_SURFACE_STIFFNESS_N_PER_M
            surface["material"]["damping_N_s_per_m"] = DEFAULT_SURFACE_DAMPING_N_S_PER_M
        write(f"{key}.generic_tissue.json", json.dumps(case, indent=2) + "\n")

        lines = open(os.path.join(HERE, f"{key}.measured.csv"), encoding="utf-8").read().splitlines()
        out = ["# subject_%d.measured.csv with a sigma row for `fallrecon diagnose` (make_diagnose_inputs.py):" % s,
               "# %.1f deg per angle, the largest difference between Table 2's initial angles and Appendix B's at" % ANGLE_SIGMA_DEG,
               "# t = 0 (subject 1's alpha excepted); seed 001 gives no SD."]
        header_done = False
        for line in lines:
            if line.startswith("#"):
                out.append(line.replace(" No sigma row: the paper gives none.", ""))
                continue
            out.append(line)
            if not header_done:
                columns = line.split(",")
                out.append(",".join(["sigma"] + ["%g" % ANGLE_SIGMA_DEG] * (len(columns) - 1)))
                header_done = True
        write(f"{key}.diagnose_angles.csv", "\n".join(out) + "\n")

        force = study["subjects"][key]["table3"]["peak_impact_force_N"]["experiment"]
        scalars = {
            "description": f"Seed 001 Table 3, subject {s}: the measured peak impact force on the hip (force plate "
                           "under the pad); sigma 5 % (001 gives no SD; the synth convention)",
            "observations": [{"name": "peak_force_N:trunk", "value": force,
                              "sigma": round(FORCE_SIGMA_FRACTION * force, 2), "unit": "N"}]}
        write(f"{key}.peak_force.json", json.dumps(scalars, indent=2) + "\n")


if __name__ == "__main__":
    main()
