"""Write models/beddoes_leishman/naca23012_identified.toml: the NACA 0012 IDENTIFIED Beddoes-Leishman
constants (models/beddoes_leishman/naca0012_identified.toml) carried unchanged onto the rotor's
NACA 23012 static table (an ASSUMPTION, stated in the file; docs/theory/beddoes_leishman.md).

    .venv/bin/python scripts/bl_fit_23012.py
"""

from pathlib import Path

from casrotor.aero.bl_coefficients import ALL_NAMES, coefficients_toml, load_coefficients, models_folder

SRC = "naca0012_identified"
OUT = models_folder() / "naca23012_identified.toml"

HEADER = f'''# Beddoes-Leishman-type coefficients for NACA 23012 (the rotor's airfoil): the NACA 0012 IDENTIFIED
# constants (models/beddoes_leishman/{SRC}.toml) carried unchanged onto the NACA 23012 static table.
# Written by scripts/bl_fit_23012.py (no value typed by hand). The blade uses it when the rotor file says
# [airfoil].beddoes_leishman_coefficients = "naca23012_identified"; absent that key, naca23012.toml.

[provenance]
source = """ASSUMPTION, no dynamic data: every number below is copied verbatim from
models/beddoes_leishman/{SRC}.toml (casrotor airfoil-fit --theory beddoes-leishman on McAlister et
al. 1982 NACA 0012 frames; see that file's provenance). No oscillating-airfoil data exist for NACA
23012 at the rotor's Reynolds number (about 2e5)."""
assumption = """Transfer by the static table: the separation point f(alpha), the static lift, drag and
moment and their deficits come from the 23012's OWN table (models/airfoils/naca23012.csv); what is
carried over are the reduced-time constants (Wagner A1, A2, b1, b2; the lags T_p, T_f and the
vortex decay T_v, in semichords travelled), the vortex feed gain K_v (per unit of lift lost to the
advancing separation of the 23012's own f) and the centre-of-pressure constants K_1, K_mv (chords).
K_1 is the fitted (dynamic) value, not the 23012's static estimate of naca23012.toml."""
reason = """The practice of Beddoes-Leishman-type models (one set of time constants per family, the
static tables carrying the section) and the lack of any 23012 dynamic data; NACA 0012 and 23012 are
both 12 % thick helicopter sections. Known limits: the 23012 stalls more abruptly from the leading
edge, and at Re ~2e5 laminar separation bubbles change stall and reattachment; the McAlister frames
are at Re up to ~4e6, M 0.03-0.3. The error of the carried constants for the rotor is unknown."""
'''

if __name__ == "__main__":
    c = load_coefficients(SRC)
    Path(OUT).write_text(coefficients_toml(c, HEADER), encoding="utf-8")
    assert load_coefficients(OUT).vector(ALL_NAMES).tolist() == c.vector(ALL_NAMES).tolist()
    print(f"wrote {OUT}")
