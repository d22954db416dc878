"""Regenerate the cross-validated dynamic-stall table of docs/theory/aerodynamics.md and the loop
plots docs/figures/dynamic_stall/frame_N.png: every shipped McAlister et al. (1982) NACA 0012
frame, five models (quasisteady; ONERA literature and identified; Beddoes-Leishman literature
and identified), the frames fitted named in the table (casrotor.aero.fit_validation).

    .venv/bin/python scripts/dynamic_stall_fit_table.py          # about 5-10 min on 2 shared cores
"""

import sys
from pathlib import Path

from casrotor.aero import fit_validation

ROOT = Path(__file__).resolve().parents[1]

if __name__ == "__main__":
    fit_validation.main(["--models", "all", "--md", str(ROOT / "docs/theory/aerodynamics.md"),
                         "--figures", str(ROOT / "docs/figures/dynamic_stall")] + sys.argv[1:])
