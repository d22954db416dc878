"""The per-interval transition factors of a rotor orbit in blade coordinates by a bordered block
solve (the same factors as casrotor.periodic.collocation.Collocation.factor_data, which solves
one dense system of d n_x per interval).

Collocation's factor of interval k is Phi_k = D_0 I - (D^T (x) I) A_k^-1 (C_0 (x) I), with
A_k = C^T (x) I - h diag(J_kr) over the d collocation points r and J_kr = df/dx there. In blade
coordinates blade m's rates depend on its own states and the inflow only, so with the states
grouped blade by blade (then the inflow) A_k is an arrow matrix: N diagonal blocks B_m of d n
(n states per blade), an inflow block G of d n_i and the borders E_m, F_m between them. The
solve eliminates the blades first:

    S = G - sum_m F_m B_m^-1 E_m,     Y_inflow = S^-1 (R_inflow - sum_m F_m B_m^-1 R_m),
    Y_m = B_m^-1 (R_m - E_m Y_inflow),

for the right-hand side R = C_0 (x) I, which is block diagonal in the same groups. Cost per
interval N (d n)^3 instead of (N d n + d n_i)^3: about N^2 = 9 times fewer operations for three
blades (largest model: 3 x 328 against 996).
"""

from __future__ import annotations

import numpy as np

from casrotor.periodic.layout import collocation_coefficients


def blade_major(n_blades: int, n_per_blade: int, n_inflow: int) -> np.ndarray:
    """Permutation of the rotor's state-major layout (entry i N + m) to blade-major groups:
    blade 0's n states, blade 1's, ..., then the inflow states."""
    order = [i * n_blades + m for m in range(n_blades) for i in range(n_per_blade)]
    return np.array(order + list(range(n_blades * n_per_blade, n_blades * n_per_blade + n_inflow)))


def _collocation_blocks(C, h, A, rows, cols):
    """The (rows, cols) group block of A_k for every interval: (K, d |rows|, d |cols|) with
    entries ordered (point r, state i) as in Collocation.factor_data."""
    K, d = A.shape[0], A.shape[1]
    sub = A[:, :, rows][:, :, :, cols]                      # (K, d, |rows|, |cols|)
    out = np.zeros((K, d, len(rows), d, len(cols)))
    for r in range(d):
        out[:, r, :, r, :] = -h * sub[:, r]
    if rows is cols:   # C^T (x) I: the collocation coefficients act on each state alone
        out += np.einsum("rj,ab->rajb", C[1:].T, np.eye(len(rows)))[None]
    return out.reshape(K, d * len(rows), d * len(cols))


def bordered_factors(method, problem, orbit, n_blades: int, n_per_blade: int, n_inflow: int) -> list:
    """[Phi_k] of ``orbit`` on collocation ``method``'s mesh (module docstring), in the rotor's
    own (state-major) layout; the same matrices as method.transition_factors to round-off.

    One interval at a time: the point Jacobians of the whole passage are formed once (K d n_x^2
    numbers, 108 MB for the 354-state rotor), but the permuted copies, the blocks and the
    solution Y of each interval only for that interval (4 MB each there, instead of 3-4 copies
    of the whole passage's, which raised the largest rotor point's peak memory by 310 MB)."""
    nx, K, d = problem.n_x, method.intervals, method.degree
    _, C, D, _ = collocation_coefficients(d, method.scheme)
    h = problem.period / K
    A = method.point_jacobians(problem, orbit.stats["collocation_states"], orbit.z, orbit.p)[:, :nx, :nx]
    A = A.reshape(K, d, nx, nx)
    perm = blade_major(n_blades, n_per_blade, n_inflow)
    inv = np.argsort(perm)
    out = []
    for k in range(K):
        Ak = A[k:k + 1][:, :, perm][:, :, :, perm]
        out.append(_interval_factor(C, D, h, Ak, n_blades, n_per_blade, nx)[inv][:, inv])
    return out


def _interval_factor(C, D, h, A, n_blades, n, nx):
    """Phi of one interval from its point Jacobians ``A`` (1, d, nx, nx) in blade-major order
    (module docstring: blades eliminated first, then the inflow's Schur complement)."""
    K, d = A.shape[0], A.shape[1]
    blades = [np.arange(m * n, (m + 1) * n) for m in range(n_blades)]
    inflow = np.arange(n_blades * n, nx)
    G = _collocation_blocks(C, h, A, inflow, inflow)
    R0 = np.kron(C[0][:, None], np.eye(n))                  # (d n, n): R_m's nonzero columns
    Ri = np.kron(C[0][:, None], np.eye(len(inflow)))
    S, rhs_i, solved = G.copy(), np.zeros((K, G.shape[1], nx)), []
    rhs_i[:, :, inflow] = Ri
    for cols in blades:
        B = _collocation_blocks(C, h, A, cols, cols)
        E = _collocation_blocks(C, h, A, cols, inflow)
        F = _collocation_blocks(C, h, A, inflow, cols)
        X = np.linalg.solve(B, np.concatenate([E, np.broadcast_to(R0, (K,) + R0.shape)], axis=2))
        BE, BR = X[:, :, :E.shape[2]], X[:, :, E.shape[2]:]
        S -= F @ BE
        rhs_i[:, :, cols] -= F @ BR
        solved.append((cols, BE, BR))
    Y_i = np.linalg.solve(S, rhs_i)                          # (K, d n_i, nx)
    Y = np.zeros((K, d, nx, nx))
    Y[:, :, inflow, :] = Y_i.reshape(K, d, len(inflow), nx)
    for cols, BE, BR in solved:
        Ym = -BE @ Y_i
        Ym[:, :, cols] += BR
        Y[:, :, cols, :] = Ym.reshape(K, d, n, nx)
    # Phi = D_0 I - sum_r D_{r+1} Y_r (blade-major; the caller turns it back to state-major)
    return D[0] * np.eye(nx) - np.einsum("r,rab->ab", D[1:], Y[0])
