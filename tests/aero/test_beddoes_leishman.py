"""Beddoes-Leishman-type (HGM four-state) theory: limits, smoothness, interface, McAlister loops.

1. Attached flow against Theodorsen (small harmonic pitch and plunge, b = U = 1): the periodic
   loop's lift harmonic must (a) equal the indicial model's own transfer function
   a C_J(k) Q + noncirculatory to 5e-3 relative (the code; what is left is the f-plateau's
   rounding and the cubic of the static curve at 1 deg, both measured below 2e-3), and (b) be
   within 2.5 % and 1.5 deg of Theodorsen's a C(k) Q + noncirculatory. Tolerance of (b): R. T.
   Jones's two-term approximation (A1, A2, b1, b2 of models/beddoes_leishman/naca0012.toml) is
   itself within 2.1 % and 1.35 deg of C(k) for k <= 2 (computed here, test_jones_error); the
   noncirculatory part is exact, so the total lift is no worse than C_J.
2. k -> 0: steady flow is a fixed point whose loads are the static curves (to the 1e-8 of the
   speed regularisation), over
   the full circle (reverse flow included); slow loops converge to them at first order in k.
3. Smoothness: CasADi's Jacobian of (state derivative, circulations) against central
   differences at points across stall, post-stall, reverse flow and small U; and no jumps of
   the Jacobian along a full-circle sweep (difference quotients halve when the step halves).
4. Identification interface: a symbolic coefficient vector gives the same model.
5. McAlister frame 10221 (attached, 5 +- 5 deg, k = 0.099): cl rms < 0.08 and below 0.7 times
   quasisteady stall's (0.110). Why 0.08: the model follows Theodorsen, |C(0.1)| = 0.83, on a
   static table whose slope is about 5 % below the test's (tests/validation/test_mcalister_loops.py),
   so it under-reaches the loop's peak by about 0.1 and an rms near 0.06 is expected (measured
   0.063). The full five-frame table is the slow test (reporting, no threshold).
"""

import math

import casadi as ca
import numpy as np
import pytest
from scipy.special import hankel2

from casrotor.aero.beddoes_leishman import (COEFFICIENT_NAMES, BeddoesLeishmanStall, load_coefficients,
                                            theory_from_vector)
from casrotor.aero.bl_mcalister import mcalister_table
from casrotor.aero.oscillation import (Oscillation, coefficients, loop_errors, mcalister_frame,
                                       mcalister_points, periodic_loop, table_linear_coefficients)
from casrotor.aero.quasisteady import QuasisteadyStall, smooth_airfoil
from casrotor.aero.section import LinearCoefficients, SectionKinematics
from casrotor.errors import InputError


def theodorsen(k):
    return hankel2(1, k) / (hankel2(1, k) + 1j * hankel2(0, k))


@pytest.fixture(scope="module")
def airfoil():
    return smooth_airfoil("naca0012")


@pytest.fixture(scope="module")
def theory(airfoil):
    # slope of the smooth static curve at 0: the deficit is then O(alpha^3) at 1 deg
    lin = LinearCoefficients(lift_slope=airfoil.lift_slope(0.0), cd0=float(airfoil.cd.numeric(0.0)),
                             cm0=float(airfoil.cm.numeric(0.0)))
    return BeddoesLeishmanStall.create(lin, airfoil)


# --- coefficient files ---------------------------------------------------------------------

def test_shipped_files_load():
    for name in ("naca0012", "naca23012"):
        c = load_coefficients(name)
        assert c.source and c.A1 + c.A2 < 1
        assert tuple(c.vector()) == tuple(getattr(c, n) for n in COEFFICIENT_NAMES)


@pytest.mark.parametrize("text, field", [
    ("[provenance]\nsource='x'\n[indicial]\nA1=0.165\nA2=0.335\nb1=0.0455\nb2=0.3\n"
     "[time_constants]\nT_p=1.7\nT_f=-3\n[moment]\nK_1=0\n", "time_constants.T_f"),
    ("[provenance]\nsource='x'\n[indicial]\nA1=0.165\nA2=0.335\nb1=0.0455\nb2=0.3\nc=1\n"
     "[time_constants]\nT_p=1.7\nT_f=3\n[moment]\nK_1=0\n", "indicial.c"),
    ("[provenance]\nsource='x'\n[indicial]\nA1=0.6\nA2=0.5\nb1=0.0455\nb2=0.3\n"
     "[time_constants]\nT_p=1.7\nT_f=3\n[moment]\nK_1=0\n", "A1 + indicial.A2"),
    ("[indicial]\nA1=0.165\n", "[provenance]"),
])
def test_bad_file_names_file_and_field(tmp_path, text, field):
    p = tmp_path / "bad.toml"
    p.write_text(text)
    with pytest.raises(InputError) as exc:
        load_coefficients(p)
    msg = str(exc.value)
    assert str(p) in msg and field in msg and "\n" not in msg


# --- 1. attached flow against Theodorsen ---------------------------------------------------

def test_jones_error():
    """The indicial approximation's own error against C(k): the bound used below."""
    c = load_coefficients("naca0012")
    k = np.geomspace(0.01, 2.0, 200)
    ratio = c.theodorsen_approximation(k) / theodorsen(k)
    assert np.max(np.abs(np.abs(ratio) - 1)) < 0.021
    assert np.max(np.abs(np.degrees(np.angle(ratio)))) < 1.35


def _harmonic(tau, values, k):
    return 2 * np.mean(values[:-1] * np.exp(-1j * k * tau[:-1]))


def _periodic(theory, kin, tau, period, n_points=721):
    """Periodic orbit of the (nearly linear) attached-flow states by Newton on the period map."""
    n = theory.n_states
    y = ca.SX.sym("y", n)
    ode = {"x": y, "t": tau, "ode": theory.state_derivative(y, kin)}
    opts = {"abstol": 1e-12, "reltol": 1e-11, "max_num_steps": 200000}
    one = ca.integrator("one", "cvodes", ode, 0.0, period, opts)
    grid = np.linspace(0.0, period, n_points)
    full = ca.integrator("full", "cvodes", ode, 0.0, list(grid[1:]), opts)
    x0 = np.array(ca.Function("q", [tau], [theory.quasisteady_states(kin)])(0.0)).ravel()
    for _ in range(4):
        fx = np.array(one(x0=x0)["xf"]).ravel()
        jac = np.column_stack([(np.array(one(x0=x0 + 1e-4 * e)["xf"]).ravel() - fx) / 1e-4 for e in np.eye(n)])
        x0 = x0 - np.linalg.solve(jac - np.eye(n), fx - x0)
    states = np.hstack([x0[:, None], np.array(full(x0=x0)["xf"])])
    cl_fn = ca.Function("cl", [y, tau], [coefficients(kin, *theory.circulations(y, kin))[0]])
    return grid, np.array(cl_fn.map(n_points)(states, grid)).ravel()


@pytest.mark.parametrize("k", [0.05, 0.1, 0.2, 0.4])
def test_pitch_vs_theodorsen(theory, k):
    amp = math.radians(1.0)
    loop = periodic_loop(theory, Oscillation(0.0, 1.0, k), n_points=721)
    measured = _harmonic(loop.tau, loop.cl, k)
    a = theory.deficits.linear.lift_slope
    alpha_hat = -1j * amp                  # alpha = amp sin(k tau)
    q_hat = (1 + 1j * k) * alpha_hat       # three-quarter-chord downwash (b = U = 1)
    noncirc = math.pi * (1j * k - 0.5 * k * k) * alpha_hat
    own = a * theory.coefficients.theodorsen_approximation(k) * q_hat + noncirc
    exact = a * theodorsen(k) * q_hat + noncirc
    assert abs(measured / own - 1) < 5e-3, (k, measured / own)
    ratio = measured / exact
    assert abs(abs(ratio) - 1) < 0.025 and abs(math.degrees(np.angle(ratio))) < 1.5, (k, abs(ratio),
                                                                                       math.degrees(np.angle(ratio)))


@pytest.mark.parametrize("k", [0.05, 0.2])
def test_plunge_vs_theodorsen(theory, k):
    """Plunge: normal velocity w = w0 sin(k tau) at zero pitch; Q = w, noncirculatory pi w'."""
    w0 = math.radians(1.0)
    tau = ca.SX.sym("tau")
    w = w0 * ca.sin(k * tau)
    kin = SectionKinematics(ux=1.0 + 0 * tau, uy=w, ux_dot=0 * tau, uy_dot=w0 * k * ca.cos(k * tau),
                            eps_dot=0 * tau, eps_ddot=0 * tau, b=1.0)
    grid, cl = _periodic(theory, kin, tau, 2 * math.pi / k)
    measured = _harmonic(grid, cl, k)
    a = theory.deficits.linear.lift_slope
    w_hat = -1j * w0
    own = a * theory.coefficients.theodorsen_approximation(k) * w_hat + math.pi * 1j * k * w_hat
    exact = a * theodorsen(k) * w_hat + math.pi * 1j * k * w_hat
    assert abs(measured / own - 1) < 5e-3, (k, measured / own)
    ratio = measured / exact
    assert abs(abs(ratio) - 1) < 0.025 and abs(math.degrees(np.angle(ratio))) < 1.5


# --- 2. k -> 0 ---------------------------------------------------------------------------

def _steady_kin(alpha, u=0.7, b=0.03):
    return SectionKinematics(ux=u * math.cos(alpha), uy=u * math.sin(alpha), ux_dot=0.0, uy_dot=0.0,
                             eps_dot=0.0, eps_ddot=0.0, b=b)


def test_steady_flow_is_the_static_curve(theory, airfoil):
    for alpha in np.radians(np.arange(-180.0, 180.0, 2.5)):
        kin = _steady_kin(alpha)
        y = theory.quasisteady_states(kin)
        ydot = np.array(ca.evalf(theory.state_derivative(y, kin))).ravel()
        g, gd, gm = (float(ca.evalf(v)) for v in theory.circulations(y, kin))
        u = float(ca.evalf(kin.speed))
        assert np.max(np.abs(ydot)) < 1e-12
        # 1e-7: the speed regularisation U_EPS changes cos(alpha) = U_x/U by (U_EPS/U)^2 ~ 2e-8
        assert abs(g / u - airfoil.cl.numeric(alpha)) < 1e-7
        assert abs(gd / u - airfoil.cd.numeric(alpha)) < 1e-7
        assert abs(gm / u - airfoil.cm.numeric(alpha)) < 1e-7


def test_slow_loops_converge_to_static(theory, airfoil):
    """10 +- 8 deg through stall: the loop's distance from the static curve shrinks like k."""
    errs = []
    for k in (0.004, 0.001):
        loop = periodic_loop(theory, Oscillation(10.0, 8.0, k), n_points=721)
        al = np.radians(loop.alpha_deg)
        errs.append([np.max(np.abs(loop.cl - airfoil.cl.numeric(al))),
                     np.max(np.abs(loop.cd - airfoil.cd.numeric(al))),
                     np.max(np.abs(loop.cm - airfoil.cm.numeric(al)))])
    errs = np.array(errs)
    assert np.all(errs[1] < 0.4 * errs[0]), errs   # first order: ratio 1/4 expected
    assert np.all(errs[1] < [0.03, 0.005, 0.003]), errs


# --- 3. smoothness -------------------------------------------------------------------------

def _rhs_function(theory):
    y = ca.SX.sym("y", theory.n_states)
    v = ca.SX.sym("v", 6)  # ux, uy, ux', uy', eps', eps''
    kin = SectionKinematics(*[v[i] for i in range(6)], b=0.03)
    out = ca.vertcat(theory.state_derivative(y, kin), *theory.circulations(y, kin))
    x = ca.vertcat(y, v)
    return ca.Function("f", [x], [out]), ca.Function("J", [x], [ca.jacobian(out, x)])


def _points(theory, alpha_deg, u, lag=0.02):
    """Columns x = (y, kinematics): steady states at alpha, pushed off by ``lag``, with rates."""
    a = np.radians(np.atleast_1d(alpha_deg))
    v = np.vstack([u * np.cos(a), u * np.sin(a), 0.3 * u + 0 * a, -0.2 * u + 0 * a, 0.4 + 0 * a, -0.3 + 0 * a])
    vs = ca.SX.sym("v", 6)
    qs = ca.Function("qs", [vs], [theory.quasisteady_states(
        SectionKinematics(vs[0], vs[1], 0, 0, 0, 0, 0.03))])
    y = np.array(qs.map(a.size)(v)) + lag * np.array([[0.3 * u], [-0.5 * u], [0.4 * u], [-1.0]])
    return np.vstack([y, v])


def _point(theory, alpha_deg, u):
    return _points(theory, alpha_deg, u)[:, 0]


@pytest.mark.parametrize("alpha_deg, u", [(3, 0.7), (13, 0.7), (15, 0.7), (16.5, 0.7), (22, 0.7),
                                          (60, 0.7), (95, 0.5), (150, 0.5), (172, 0.5), (-176, 0.5),
                                          (-14, 0.7), (-95, 0.05), (120, 0.03)])
def test_jacobian_against_differences(theory, alpha_deg, u):
    f, jac = _rhs_function(theory)
    x = _point(theory, alpha_deg, u)
    j = np.array(jac(x))
    h = 1e-6
    fd = np.column_stack([(np.array(f(x + h * e)) - np.array(f(x - h * e))).ravel() / (2 * h)
                          for e in np.eye(x.size)])
    scale = np.maximum(1.0, np.abs(j))
    assert np.max(np.abs(fd - j) / scale) < 1e-5, np.max(np.abs(fd - j) / scale)


def test_jacobian_has_no_jumps_over_the_full_circle(theory):
    """C1: along a full-circle sweep the largest change of the Jacobian between neighbours
    halves when the step halves (a jump would not shrink)."""
    _, jac = _rhs_function(theory)
    maxes = []
    for step in (0.1, 0.05):
        al = np.arange(-180.0, 180.0, step)
        pts = _points(theory, al, 0.6)
        js = np.array(jac.map(al.size)(pts)).reshape(-1, al.size, order="F")
        js = js.reshape(jac.size1_out(0), jac.size2_out(0), al.size, order="F")
        maxes.append(np.max(np.abs(np.diff(js, axis=2))))
    assert maxes[1] < 0.6 * maxes[0], maxes


# --- 4. identification interface -----------------------------------------------------------

def test_symbolic_coefficient_vector(theory, airfoil):
    lin = theory.deficits.linear
    p = ca.SX.sym("p", len(COEFFICIENT_NAMES))
    sym = theory_from_vector(p, COEFFICIENT_NAMES, linear=lin, airfoil=airfoil)
    y = ca.SX.sym("y", 4)
    kin = SectionKinematics(0.6, 0.2, 0.1, -0.05, 0.3, 0.1, 0.03)
    out_sym = ca.Function("s", [y, p], [ca.vertcat(sym.state_derivative(y, kin), *sym.circulations(y, kin))])
    out_num = ca.Function("n", [y], [ca.vertcat(theory.state_derivative(y, kin), *theory.circulations(y, kin))])
    y0 = np.array([0.02, 0.05, 0.2, 0.4])
    c = theory.coefficients.vector()
    assert np.allclose(np.array(out_sym(y0, c)), np.array(out_num(y0)), rtol=1e-13, atol=1e-14)
    grad = np.array(ca.Function("g", [y, p], [ca.jacobian(out_sym(y, p), p)])(y0, c))
    assert np.all(np.isfinite(grad)) and np.any(grad != 0)


# --- 5. McAlister ----------------------------------------------------------------------------

def _cl_rms(frame, cls):
    f = mcalister_frame(frame)
    af = smooth_airfoil("naca0012").with_mach(f["mach"])
    th = cls.create(table_linear_coefficients(af), af)
    loop = periodic_loop(th, Oscillation(f["mean_deg"], f["amplitude_deg"], f["k"]))
    a, v = mcalister_points(frame, "cl")
    return float(np.sqrt(np.mean(loop_errors(loop, a, v) ** 2))), loop


def test_attached_frame_10221():
    rms, loop = _cl_rms(10221, BeddoesLeishmanStall)
    rms_qs, _ = _cl_rms(10221, QuasisteadyStall)
    assert loop.periodicity < 1e-6
    assert rms < 0.08 and rms < 0.7 * rms_qs, (rms, rms_qs)


@pytest.mark.slow
def test_mcalister_table_report(capsys):
    """The five-frame table of docs/theory/beddoes_leishman.md (reporting; no threshold)."""
    rows = mcalister_table()
    with capsys.disabled():
        for r in rows:
            print(r[:7])
    assert all(np.isfinite(r[3]) for r in rows if r[1] == "beddoes-leishman")


# --- 6. in the blade model -------------------------------------------------------------------

def _blade_point(theory_name, mu, theta0, alpha_s, method):
    """The lag damping of the rigid blade with ``theory_name`` (through the registry and the
    one point builder, as every command solves it)."""
    from casrotor.blade.point import analyse_orbit, blade_model, periodic_problem
    from casrotor.blade.spec import BladeSpec
    from casrotor.rotor.loader import load_rotor
    from casrotor.rotor.operating import OperatingPoint
    from casrotor.blade.defaults import SEED_SPANWISE
    # the seed's five midpoint stations, on which the values quoted below were measured
    model = blade_model(load_rotor(), BladeSpec("rigid-flap-lag", theory_name, SEED_SPANWISE))
    problem = periodic_problem(model, OperatingPoint.from_degrees(mu=mu, alpha_s_deg=alpha_s, theta0_deg=theta0))
    orbit = method.solve(problem, None)
    return model, analyse_orbit(model, problem, orbit).mode("lag-1").damping_per_s


def test_blade_hover_point():
    """Drops into the blade model: 4 states x 5 stations; hover (attached flow) lag damping near
    quasisteady theory's 0.1560 1/s: the theories differ only by the attached-flow lag there
    (ONERA: 0.1490, B-L: 0.1503, collocation N = 80)."""
    from casrotor.periodic.collocation import Collocation
    model, sigma = _blade_point("beddoes-leishman", 0.0, 3.0, 0.0, Collocation(intervals=40))
    assert model.n_x == 2 * model.n_q + 4 * 5
    assert sum(n.startswith("x_4@") for n in model.state_names) == 5
    assert abs(sigma - 0.1503) < 2e-4, sigma


@pytest.mark.slow
def test_blade_stalled_point_collocation_vs_shooting():
    """mu 0.3, theta0 3 deg, alpha_s 16 deg (reverse flow and stall on the retreating side):
    measured -0.427495 (collocation N = 80) and -0.427453 (shooting), 50 s."""
    from casrotor.periodic.collocation import Collocation
    from casrotor.periodic.shooting import Shooting
    _, s_col = _blade_point("beddoes-leishman", 0.3, 3.0, 16.0, Collocation(intervals=80))
    _, s_sh = _blade_point("beddoes-leishman", 0.3, 3.0, 16.0, Shooting(tol=1e-9))
    assert abs(s_col - s_sh) < 1e-4, (s_col, s_sh)
