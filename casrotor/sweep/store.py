"""An output folder that holds a sweep safely: written point by point, atomically, resumable.

Files in the folder:
- ``sweep.csv``: the tidy rows of every finished point (rewritten atomically after each point);
- ``sweep_state.json``: the settings fingerprint and the finished points;
- ``orbit_<branch>.npz``: the last converged orbit of each branch (warm start on resume);
- ``inflow_orbit.csv`` (rotor-level sweeps with dynamic inflow): the inflow states' periodic
  orbit of every finished point, tidy rows (casrotor.sweep.rotor_branch.INFLOW_ORBIT_COLUMNS);
- ``.casrotor.lock`` while a run writes (casrotor.folder_lock): a second run into the same
  folder is refused with one line naming the holder.

Every row of ``sweep.csv`` also carries the rotor's name and the casrotor version that
computed it (columns ``rotor`` and ``casrotor_version``), so a copied CSV still says what it
is. The mode label is the column ``label``, as in ``seed_figures.csv``; a folder written before
(column ``mode``) is read and resumed as before.

A run into a folder that already holds a sweep refuses unless told to ``resume`` (continue it:
finished points are kept and skipped; the settings must be identical, or the differing ones are
named) or to ``overwrite``. Nothing finished is ever lost to a kill: each file is replaced only
by a complete new version; after a kill, only casrotor's own temporary files
(``.casrotor-*.tmp``) are removed, and only by the run that holds the lock and may write.
"""

from __future__ import annotations

import hashlib
import json
import os

from casrotor import __version__, interrupts
from casrotor.errors import InputError
from casrotor.folder_lock import FolderLock
from casrotor.io import load_orbit, read_csv, remove_own_temporaries, save_orbit, write_csv, write_text
from casrotor.sweep.continuation import CSV_COLUMNS as POINT_COLUMNS

STATE = "sweep_state.json"
CSV = "sweep.csv"
SIDE_CSV = "inflow_orbit.csv"
CSV_COLUMNS = POINT_COLUMNS + ("rotor", "casrotor_version")
OLD_NAMES = {"mode": "label"}  # column renames since earlier versions: old -> new


def _num(v) -> float:
    """A CSV cell (string when read back, float when written) as a float for comparison."""
    return float(v)


def file_digest(path) -> str:
    with open(path, "rb") as fh:
        return hashlib.sha256(fh.read()).hexdigest()[:16]


class SweepStore:
    """Book-keeping of one sweep folder (see module docstring)."""

    def __init__(self, folder: str, settings: dict, *, resume: bool = False, overwrite: bool = False,
                 point_columns: tuple = POINT_COLUMNS, side_columns: tuple | None = None):
        """``point_columns``: the columns of a point's rows (the single blade's by default; the
        rotor-level sweep's casrotor.sweep.rotor_branch.ROTOR_COLUMNS); ``side_columns``: those
        of the rows of SIDE_CSV (None: no such file)."""
        self.folder = folder
        self.columns = tuple(point_columns) + ("rotor", "casrotor_version")
        self.side_columns = side_columns
        self.settings = json.loads(json.dumps(settings))  # plain JSON types, comparable
        try:
            os.makedirs(folder, exist_ok=True)
        except OSError as exc:
            raise InputError(f"cannot create output directory {folder!r}: {exc.strerror}") from None
        self.lock = FolderLock(folder)  # before anything is read or written here
        try:
            self._open(resume, overwrite)
        except BaseException:
            self.lock.release()
            raise
        # a kill during a write leaves only a temporary file behind: remove casrotor's own
        remove_own_temporaries(folder)

    def _open(self, resume: bool, overwrite: bool) -> None:
        """Read the finished points of a sweep to resume, or refuse, or clear for overwrite."""
        folder = self.folder
        state_path = os.path.join(folder, STATE)
        self.done: dict = {}
        self.rows: list = []
        self.side_rows: list = []
        if os.path.exists(state_path) and not overwrite:
            if not resume:
                raise InputError(f"{folder!r} already holds a sweep; use --resume to continue it "
                                 f"or --overwrite to replace it")
            try:
                with open(state_path) as fh:
                    state = json.load(fh)
            except (OSError, json.JSONDecodeError) as exc:
                raise InputError(f"cannot read {state_path}: {exc}") from None
            old = state.get("settings", {})
            changed = sorted(k for k in set(old) | set(self.settings) if old.get(k) != self.settings.get(k))
            if changed:
                raise InputError(f"settings changed since the sweep in {folder!r} was started: "
                                 f"{', '.join(changed)}; use another --out or --overwrite")
            self.done = {k: list(v) for k, v in state.get("done", {}).items()}
            csv_path = os.path.join(folder, CSV)
            self.rows = [self._upgraded(r) for r in read_csv(csv_path)] if os.path.exists(csv_path) else []
            side_path = os.path.join(folder, SIDE_CSV)
            if self.side_columns is not None and os.path.exists(side_path):
                self.side_rows = read_csv(side_path)
        elif overwrite:
            for name in os.listdir(folder):
                if name in (STATE, CSV, SIDE_CSV) or (name.startswith("orbit_") and name.endswith(".npz")):
                    os.remove(os.path.join(folder, name))

    def _upgraded(self, row: dict) -> dict:
        """A row read back from sweep.csv in today's columns (renamed ones, metadata added)."""
        row = {OLD_NAMES.get(k, k): v for k, v in row.items()}
        return {"rotor": self.settings.get("rotor", ""),
                "casrotor_version": self.settings.get("casrotor", __version__)} | row

    def close(self) -> None:
        """Release the folder's lock (also done when the process exits)."""
        self.lock.release()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def finished(self, branch_key: str) -> list:
        return self.done.get(branch_key, [])

    def warm_start(self, branch_key: str):
        """(orbit, value) of the last finished point of a branch, or (None, None)."""
        path = self._orbit_path(branch_key)
        if self.done.get(branch_key) and os.path.exists(path):
            return load_orbit(path), self.done[branch_key][-1]
        return None, None

    def record(self, branch_key: str, value: float, rows: list, orbit=None, side_rows=None) -> None:
        """Save one finished point: orbit first, then CSV (and SIDE_CSV with ``side_rows``),
        then the state that names it done (as one unit that an interrupt's hard exit waits for,
        casrotor.interrupts.critical). Rows of the same point already in the CSV (written
        before a kill that came before the state was) are replaced, never repeated."""
        meta = {"rotor": self.settings.get("rotor", ""), "casrotor_version": __version__}
        new = [r | meta for r in rows]
        same = {(_num(r["theta0_deg"]), _num(r["mu"])) for r in new}
        with interrupts.critical():
            if orbit is not None:
                save_orbit(self._orbit_path(branch_key), orbit)
            self.rows = [r for r in self.rows if (_num(r["theta0_deg"]), _num(r["mu"])) not in same] + new
            write_csv(os.path.join(self.folder, CSV), self.rows, self.columns)
            if self.side_columns is not None:
                self.side_rows = [r for r in self.side_rows
                                  if (_num(r["theta0_deg"]), _num(r["mu"])) not in same] + list(side_rows or [])
                write_csv(os.path.join(self.folder, SIDE_CSV), self.side_rows, self.side_columns)
            self.done.setdefault(branch_key, []).append(value)
            state = {"settings": self.settings, "done": self.done}
            write_text(os.path.join(self.folder, STATE), json.dumps(state, indent=1))

    def _orbit_path(self, branch_key: str) -> str:
        safe = "".join(c if c.isalnum() or c in "-_." else "_" for c in branch_key)
        return os.path.join(self.folder, f"orbit_{safe}.npz")
