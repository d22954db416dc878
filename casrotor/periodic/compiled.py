"""CasADi Functions compiled to C shared libraries, cached on disk by the hash of their source.

CasADi evaluates SX Functions in a virtual machine (about 5 ns per instruction on the project's
machine). The per-point Jacobian of the collocation equations is evaluated N d times per IPOPT
iteration and once more for the Floquet factors; compiled by the C compiler it runs about ten
times faster (rigid flap-lag: 5.9 ms -> 0.62 ms for the 160 points of the default mesh;
docs/performance.md, "Compiled point Jacobians"). Compiling costs seconds (tens of seconds for
the largest models), so the library is kept: the generated C source is hashed together with
the compiler command, and a library of that hash is reused by later processes. Nothing here
changes the arithmetic: the compiled Function is the same expression graph.

The cache lives in ``$CASROTOR_CACHE`` or ``$XDG_CACHE_HOME/casrotor`` (default
``~/.cache/casrotor``), under ``jit/``; deleting it is always safe. The compiler is ``$CC`` or
the first of cc, gcc, clang on the PATH.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
import tempfile
from pathlib import Path

import casadi as ca

from casrotor.errors import InputError

# -O1: measured on the flap-lag-torsion point Jacobian, -O2 compiles ~2x longer for a few
# percent faster code; -O0 code is ~3x slower than -O1.
DEFAULT_FLAGS = ("-O1",)


def cache_dir() -> Path:
    """Directory holding the compiled libraries (created on demand)."""
    root = os.environ.get("CASROTOR_CACHE")
    if root:
        base = Path(root)
    else:
        base = Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache")) / "casrotor"
    return base / "jit"


def find_compiler() -> str:
    """Path of the C compiler; InputError naming what was looked for if there is none."""
    cc = os.environ.get("CC")
    candidates = [cc] if cc else ["cc", "gcc", "clang"]
    for name in candidates:
        path = shutil.which(name)
        if path:
            return path
    raise InputError(f"compiled evaluation needs a C compiler; none of {', '.join(candidates)} is on the PATH "
                     "(install one, set CC, or run without jit)")


def compile_function(fun: ca.Function, flags=DEFAULT_FLAGS, options: dict | None = None) -> ca.Function:
    """``fun`` as a Function evaluated by compiled C code (same name, inputs and outputs);
    ``options``: options of the loaded external Function (ca.external).

    The library is looked up by the SHA-256 of the generated source, the compiler path and
    the flags; it is built only if absent, into a temporary file renamed into place, so that
    concurrent processes never load a half-written library."""
    compiler = find_compiler()
    name = fun.name()
    gen = ca.CodeGenerator(f"{name}.c", {"with_header": False})
    gen.add(fun)
    source = gen.dump()
    digest = hashlib.sha256("\0".join([source, compiler, *flags]).encode()).hexdigest()[:20]
    target = cache_dir() / f"{name}_{digest}.so"
    if not target.exists():
        _build(source, target, compiler, flags)
    return ca.external(name, str(target), options or {})


def _build(source: str, target: Path, compiler: str, flags) -> None:
    target.parent.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(dir=target.parent) as tmp:
        c_file = Path(tmp) / "f.c"
        c_file.write_text(source)
        so_file = Path(tmp) / "f.so"
        cmd = [compiler, *flags, "-shared", "-fPIC", "-o", str(so_file), str(c_file), "-lm"]
        done = subprocess.run(cmd, capture_output=True, text=True)
        if done.returncode != 0:
            raise InputError(f"compiling {target.name} failed ({' '.join(cmd[:2])} ...): "
                             f"{done.stderr.strip().splitlines()[-1] if done.stderr.strip() else 'no message'}")
        os.replace(so_file, target)
