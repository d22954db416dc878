"""Why deep-stall cl stays at rms ~0.26-0.29 for the identified sets: the error split by stroke
(upstroke / downstroke), cl at the top of the stroke, and the static curve at the frame's Mach
number, for the deep-stall target frames (15 +- 10 deg, k 0.05-0.15) and the fitted deep frames.

    .venv/bin/python scripts/dynamic_stall_fit_diagnosis.py       # about 1-2 min

Columns (per model ON id / BL id): cl rms on the upstroke and on the downstroke (model minus
point, oscillation.loop_errors); cl at alpha max (model) against the measured point nearest the
top; the measured downstroke cl minimum and the model's; the static table's cl max and its cl at
the top of the stroke (TN 3361 with Prandtl-Glauert at the frame's Mach number, as the models use).
"""

import numpy as np

from casrotor.aero import fit_validation as fv
from casrotor.aero.beddoes_leishman import load_coefficients
from casrotor.aero.onera import load_onera_coefficients
from casrotor.aero.oscillation import digitised_upstroke, loop_errors, mcalister_frames, mcalister_points
from casrotor.aero.quasisteady import smooth_airfoil

MODELS = ("onera-identified", "bl-identified")


def main():
    frames = mcalister_frames()
    sets = {"onera-identified": load_onera_coefficients("naca0012_identified"),
            "bl-identified": load_coefficients("naca0012_identified")}
    todo = [fr for fr, f in sorted(frames.items()) if fv.is_deep_target(f)]
    print("| frame | M | cl rms up ON / BL | cl rms down ON / BL | cl at top meas. / ON / BL "
          "| down cl min meas. / ON / BL | static cl max / at top |")
    print("|---|---|---|---|---|---|---|")
    for fr in todo:
        f = frames[fr]
        loops = fv.frame_loops(fr, f, "naca0012", sets, MODELS)
        a, v = mcalister_points(fr, "cl")
        up = digitised_upstroke(a)
        top = f["mean_deg"] + f["amplitude_deg"]
        i_top = int(np.argmin(np.abs(a - top)))
        cells = [str(fr), f"{f['mach']:g}"]
        rms = {m: [float(np.sqrt(np.mean(loop_errors(loops[m], a, v)[up == s] ** 2))) for s in (True, False)]
               for m in MODELS}
        cells.append(" / ".join(f"{rms[m][0]:.3f}" for m in MODELS))
        cells.append(" / ".join(f"{rms[m][1]:.3f}" for m in MODELS))
        at_top = [float(loops[m].cl[np.argmax(loops[m].alpha_deg)]) for m in MODELS]
        cells.append(f"{v[i_top]:.2f} / " + " / ".join(f"{x:.2f}" for x in at_top))
        down_min = [float(loops[m].branch(False)[1].min()) for m in MODELS]
        cells.append(f"{v[~up].min():.2f} / " + " / ".join(f"{x:.2f}" for x in down_min))
        af = smooth_airfoil("naca0012").with_mach(f["mach"])
        al = np.radians(np.linspace(0, 30, 301))
        cl_s = np.array(af.cl.numeric(al)).ravel()
        cells.append(f"{cl_s.max():.2f} / {float(np.array(af.cl.numeric(np.radians(top))).ravel()[0]):.2f}")
        print("| " + " | ".join(cells) + " |", flush=True)


if __name__ == "__main__":
    main()
