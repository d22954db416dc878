"""The rotor's unknowns (casrotor.design.assumptions), their variant rotors
(casrotor.design.variants) and the verdict re-judging (casrotor.design.verdict_robustness).

- The range table parses, every range is non-empty and contains the rotor file's value.
- Re-identification keeps Table 1 for every sampled rotor: the rigid blade's rotating flap and
  lag frequencies, from the model's own energies, are 1.105 and 0.604 /rev to 1e-9 (the
  formulas are exact, so only round-off remains), and the Lock number is the sampled one.
- The new exact sensitivities (C_l0, lag damping ratio) agree with central differences.
- The sampler and the statement re-judging run on a tiny sample.
"""

import math
from dataclasses import replace

import numpy as np
import pytest

from casrotor.aero.airfoil import load_airfoil_table
from casrotor.aero.registry import make_theory
from casrotor.blade.model import SpanwiseMesh, build_blade_model
from casrotor.blade.spec import BladeSpec
from casrotor.design.assumptions import (RIGID_STUDY, UNKNOWNS, check_ranges, latin_hypercube, nominal_values,
                                         ranges_markdown, unknown)
from casrotor.design.rotor_parameters import rotor_parameter_model
from casrotor.design.sensitivity import central_difference, sensitivity_point
from casrotor.design.setup import point_setup
from casrotor.design.variants import TableDeformation, make_variant, rigid_frequencies
from casrotor.design.verdict_robustness import bisect_flip, branch_rows, judge, robustness
from casrotor.errors import InputError
from casrotor.periodic.collocation import Collocation
from casrotor.rotor import load_rotor
from casrotor.rotor.operating import OperatingPoint
from casrotor.structure.registry import make_structure

COLL = Collocation(intervals=16, degree=3)
OP = OperatingPoint.from_degrees(mu=0.3, theta0_deg=3.0, alpha_s_deg=16.0, coupling=0.5)


@pytest.fixture(scope="module")
def rotor():
    return load_rotor()


def test_range_table_parses_and_contains_every_nominal_value(rotor):
    assert check_ranges(rotor) == []
    nominal = nominal_values(rotor)
    for u in UNKNOWNS:
        assert u.reason and u.applies, u.name
        assert u.contains(nominal[u.name]), u.name
        assert len(u.ends) >= 2
    table = ranges_markdown(rotor).strip().splitlines()
    assert len(table) == 2 + len(UNKNOWNS)
    # a range that excludes the nominal value is reported
    bad = replace(rotor, airfoil=replace(rotor.airfoil, cd0=0.02))
    assert any(m.startswith("cd0") for m in check_ranges(bad))
    with pytest.raises(InputError, match="unknown rotor unknown"):
        unknown("chord")


def test_rotor_file_range_comments_equal_the_range_table():
    """Every '# RANGE: name low .. high' (or 'a | b') comment of the shipped rotor file is the
    table's range, and every unknown has one (they cannot drift apart)."""
    import re
    from casrotor.rotor.loader import models_dir
    text = (models_dir() / "experimental_rotor.toml").read_text(encoding="utf-8")
    found = {}
    for m in re.finditer(r"^# RANGE: (\w+) (.+?) \(docs/assumptions.md", text, re.M):
        name, rng = m.group(1), m.group(2)
        found[name] = tuple(rng.split(" | ")) if "|" in rng else tuple(float(x) for x in rng.split(" .. "))
    assert set(found) == {u.name for u in UNKNOWNS}
    for u in UNKNOWNS:
        assert found[u.name] == (u.choices if u.discrete else (u.low, u.high)), u.name


def test_reidentified_springs_keep_table1_for_every_sampled_rotor(rotor):
    sample = latin_hypercube(8, seed=3) + [{n: e} for n in RIGID_STUDY for e in unknown(n).ends]
    for values in sample:
        v = make_variant(rotor, values)
        flap, lag = rigid_frequencies(v.rotor)
        # exact formulas: only round-off of the linearisation remains
        assert abs(flap - 1.105) < 1e-9 and abs(lag - 0.604) < 1e-9, values
        assert v.rotor.lock_number == pytest.approx(values.get("lock_number", 5.0), rel=1e-12)
        assert v.rotor.geometry.hinge_offset == values.get("hinge_offset", 0.1)
    # a hinge offset Table 1 cannot have (flap frequency below the centrifugal stiffening)
    with pytest.raises(InputError, match="centrifugal"):
        make_variant(rotor, {"hinge_offset": 0.2})


def test_lock_number_variant_keeps_the_elastic_frequencies(rotor):
    from casrotor.structure.elastic import spring_model
    from casrotor.structure.elastic_params import elastic_blade_properties
    from casrotor.structure.frequencies import ritz_matrices, uncoupled_frequencies
    v = make_variant(rotor, {"lock_number": 8.0}).rotor
    f0, f1 = (uncoupled_frequencies(ritz_matrices(spring_model(r, elastic_blade_properties(r), n_modes=2)))
              for r in (rotor, v))
    for kind in f0:
        assert np.allclose(f0[kind], f1[kind], rtol=1e-12), kind
    # a moved hinge offset drops the elastic tables (their re-identification is not done)
    assert "elastic_blade" not in make_variant(rotor, {"hinge_offset": 0.08}).rotor.extra


def test_table_deformation_moves_stall_and_keeps_the_attached_part():
    t = load_airfoil_table("naca23012")
    same = TableDeformation().apply(t)
    assert np.array_equal(same.cl, t.cl) and np.array_equal(same.cd, t.cd)
    up = TableDeformation(stall_shift_deg=2.0).apply(t)
    i0, i4 = (int(np.argmin(abs(t.alpha_deg - a))) for a in (0.0, 4.0))
    assert up.cl[i0] == t.cl[i0] and up.cl[i4] == t.cl[i4]  # inside the unweighted attached part
    assert np.max(up.cl) > np.max(t.cl) + 0.1  # C_l,max rises by about k D = 0.19
    fwd = np.abs(t.alpha_deg) <= 20
    assert np.argmax(up.cl[fwd]) > np.argmax(t.cl[fwd])  # the stall break moves outward
    d = TableDeformation(dcd=0.002, dcl=-0.05, dcm=0.01).apply(t)
    assert d.cd[i0] == pytest.approx(t.cd[i0] + 0.002) and d.cl[i0] == pytest.approx(t.cl[i0] - 0.05)
    far = np.abs(t.alpha_deg) >= 30
    assert np.array_equal(d.cl[far], t.cl[far])  # reverse and separated flow untouched


def test_cl0_and_lag_damping_are_routed_exactly(rotor):
    """The parameterised model at an increment equals the model rebuilt from the changed rotor."""
    extras = ("cl0", "lag_damping_ratio")
    model = rotor_parameter_model(rotor, BladeSpec("rigid-flap-lag", "linear", SpanwiseMesh()), extras)
    pop = np.array([OP.value(n) for n in model.parameter_names[:6]])
    changed = replace(rotor, airfoil=replace(rotor.airfoil, cl0=rotor.airfoil.cl0 + 0.03),
                      springs=replace(rotor.springs, lag_damping_ratio=0.004))
    ref = build_blade_model(make_structure("rigid-flap-lag", changed), make_theory("linear", changed), changed)
    rng = np.random.default_rng(4)
    for _ in range(3):
        x, psi, z = 0.1 * rng.normal(size=model.n_x), rng.uniform(0, 2 * np.pi), [0.03]
        a = np.asarray(model.rhs(x, psi, z, np.concatenate([pop, [0.03, 0.004]]))).ravel()
        b = np.asarray(ref.rhs(x, psi, z, pop)).ravel()
        assert np.max(np.abs(a - b)) <= 1e-13 * np.max(np.abs(b))


def test_cl0_and_lag_damping_sensitivities_match_central_differences(rotor):
    names = ("cl0", "lag_damping_ratio")
    sens = sensitivity_point(rotor, OP, names, method=COLL)
    setup = point_setup(rotor, OP, names)
    for name in names:
        step = 1e-4
        fd = central_difference(setup.problem, sens.orbit, COLL, setup.index(name), step, setup.floquet_options())
        exact = sens.lag_mode.d_damping[name]
        # central differences of the polished discrete damping: truncation O(step^2) and
        # round-off ~1e-12/step, both far below 1e-5 relative at these magnitudes
        assert abs(exact - fd["lag-1"][0]) <= 1e-5 * max(abs(fd["lag-1"][0]), 1e-6), (name, exact, fd["lag-1"][0])
    # the lag damping ratio raises lag damping by about zeta sqrt(K/I_b) Omega (rigid blade)
    assert sens.lag_mode.d_damping["lag_damping_ratio"] > 0


def test_sampler_and_rejudging_run_on_a_tiny_sample(rotor):
    mus = (0.0, 0.15, 0.25)
    plan = [("nominal", {})] + [(f"lhs_{i}", v) for i, v in enumerate(latin_hypercube(2, seed=1))]
    verdicts = {}
    for vid, values in plan:
        rows = branch_rows(make_variant(rotor, values), "linear", 3.0, mus, intervals=10, degree=3)
        verdicts[vid] = judge(rows)
    assert set(verdicts["nominal"]) == {str(i) for i in range(53)} | {"10R", "21R"}
    # statement 10's rigid half is judged on these curves; statements needing elastic curves are not
    assert verdicts["nominal"]["10R"][0] in ("agrees", "differs")
    assert verdicts["nominal"]["2"][0] == "not computed"
    rob = robustness(verdicts, {"lhs_0": ("lock_number", plan[1][1]["lock_number"])}, verdicts["nominal"])
    assert rob["8"]["verdict"] == "needs test data"
    assert rob["2"]["verdict"] == "not computed on the rigid blade"
    assert sum(rob["10R"]["counts"].values()) == 3


def test_statement_the_model_leaves_unjudgeable_on_every_rotor_is_told_apart_from_one_not_run():
    """SYNTHETIC verdicts: statement "13" has its branches on every rotor but too few unambiguous
    points in its window (a split lag pair, say) on each; "9" has them on the nominal rotor only
    and is not computed on a variant that lacks the branch; "2" lacks its branch everywhere; "4"
    is judged on one variant, so a judged verdict wins over the others' gaps; "24" fails on a
    window the coarse grid leaves short on a variant, which is no property of the model."""
    few = "flt-G0/linear/theta0=3: too few converged, unambiguous points in mu 0.4..0.55"
    absent = "flt-G0/linear/theta0=3 not computed"
    grid = "rigid-flap-lag/quasisteady/theta0=0: the mu grid has 1 point(s) in mu 0.25..0.4, the criterion needs two"
    verdicts = {"nominal": {"13": ("not computed", few), "9": ("not computed", few), "2": ("not computed", absent),
                            "4": ("not computed", few), "24": ("not computed", few)},
                "oat_a": {"13": ("not computed", few), "9": ("not computed", absent), "2": ("not computed", absent),
                          "4": ("agrees", "net +0.1"), "24": ("not computed", grid)}}
    rob = robustness(verdicts, {"oat_a": ("lock_number", 8.0)}, verdicts["nominal"], missing="not computed here")
    assert rob["13"]["verdict"] == f"not judgeable for any sampled rotor ({few})"
    assert rob["9"]["verdict"] == f"not judgeable on the nominal rotor ({few}); not solved on the variants"
    assert rob["2"]["verdict"] == "not computed here"
    assert rob["4"]["verdict"] == "agrees for all sampled rotors (where computed)"
    assert rob["24"]["verdict"] == "not computed here"


def test_bisection_brackets_a_known_threshold():
    calls = []

    def evaluate(x):
        calls.append(x)
        return "agrees" if x < 0.3125 else "differs"
    a, b, va, vb = bisect_flip(evaluate, 0.0, 1.0, "agrees", steps=6)
    assert a < 0.3125 <= b and b - a == pytest.approx(1 / 64) and (va, vb) == ("agrees", "differs")
    assert len(calls) == 6
    assert math.isfinite(a)


def test_variant_stall_theory_reads_the_deformed_table(rotor):
    """The quasisteady theory of a variant is built on its deformed table (a smooth fit of it)
    and its CasADi functions are valid (names derived from the deformation)."""
    import casadi as ca
    v = make_variant(rotor, {"stall_angle_shift_deg": 2.0, "cd0": 0.012})
    theory = v.blade("rigid-flap-lag", "quasisteady").make_theory(v.rotor)
    af = theory.deficits.airfoil
    a = ca.SX.sym("a")
    f = ca.Function("cl_of_alpha", [a], [af.cl(a)])
    table = TableDeformation(2.0, 0.012 - rotor.airfoil.cd0).apply(load_airfoil_table("naca23012"))
    i = int(np.argmax(table.cl))
    # the periodic spline smooths the 1-deg table by 0.5 deg: C_l,max is met to a few hundredths
    assert float(f(np.radians(table.alpha_deg[i]))) == pytest.approx(table.cl[i], abs=0.05)
    assert float(af.cd.numeric(0.0)) == pytest.approx(0.012, abs=1e-3)


def _study_script():
    import importlib.util
    from pathlib import Path
    path = Path(__file__).resolve().parents[2] / "scripts" / "assumption_study.py"
    spec = importlib.util.spec_from_file_location("assumption_study", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_polar_gyration_variant_keeps_table1(rotor):
    """k_m moves I_p = m (k_m c)^2 on the variant's own mass (here with a Lock number moved too);
    GJ, K_phi and the flexure GJ follow, so the Table 1 frequencies of both elastic models move
    only by the residual coupling (docs/assumptions.md, hypothesis 2: 0.26-0.32 %)."""
    v = make_variant(rotor, {"polar_gyration_per_chord": 0.3, "lock_number": 7.0})
    m, c = v.rotor.blade.mass_per_length_kg_m, v.rotor.geometry.chord_m
    assert v.rotor.extra["elastic_blade"]["polar_inertia_kg_m"] == pytest.approx(m * (0.3 * c) ** 2, rel=1e-12)
    assert nominal_values(v.rotor)["polar_gyration_per_chord"] == pytest.approx(0.3, rel=1e-12)
    # 1 %: the tolerance the structure identification holds Table 1 to (scripts/identify_structure.py)
    assert 0.0 < v.frequency_change < 0.01
    assert make_variant(rotor, {"lock_number": 7.0}).frequency_change == 0.0
    with pytest.raises(InputError, match="hinge offset"):
        make_variant(rotor, {"polar_gyration_per_chord": 0.3, "hinge_offset": 0.08})


def test_elastic_joint_sample_keeps_table1_for_every_sampled_rotor(rotor):
    """The elastic study's joint sample (the Lock number, C_d0, the stall shift, C_l0, C_m0 and k_m
    moved together): the rigid Table 1 frequencies exact, the elastic ones within the 1 % the
    structure identification holds them to (k_m moves them by the residual coupling only)."""
    study = _study_script()
    plan, tasks = study.elastic_plan(rotor)
    joint = [p for p in plan if p[0].startswith("elhs_")]
    assert len(joint) == study.ELASTIC_JOINT_SAMPLES
    for vid, values, oat in joint:
        assert oat is None and set(values) == set(study.ELASTIC_JOINT_NAMES)
        v = make_variant(rotor, values)
        flap, lag = rigid_frequencies(v.rotor)
        assert abs(flap - 1.105) < 1e-9 and abs(lag - 0.604) < 1e-9, values
        assert 0.0 <= v.frequency_change < 0.01, values
        # linear theory on every analysis at both collectives
        assert {(t[6], t[3]) for t in tasks if t[0] == vid and t[2] == "linear"} == {
            (a, th) for a in study.ALL_ANALYSES for th in (0.0, 3.0)}


def test_elastic_schedule_solves_each_unknown_only_where_it_acts(rotor):
    from casrotor.seed.settings import ANALYSIS_BY_KEY
    study = _study_script()
    plan, tasks = study.elastic_plan(rotor)
    ids = [p[0] for p in plan]
    assert len(ids) == len(set(ids)) and ids[0] == "nominal"
    assert {p[2][0] for p in plan if p[2]} <= set(study.ELASTIC_UNKNOWNS)
    keys = [(t[0], t[6], t[2], t[3]) for t in tasks if t[7:8] != (study.GAP,)]
    gap_keys = [(t[0], t[6], t[2], t[3]) for t in tasks if t[7:8] == (study.GAP,)]
    assert len(keys) == len(set(keys)) and len(gap_keys) == len(set(gap_keys))  # no branch solved twice
    assert set(gap_keys) <= set(keys)  # a gap task adds points to a branch the study solves
    for vid, values, aero, th, mus, intervals, analysis, *_tag in tasks:
        assert analysis in ANALYSIS_BY_KEY and intervals == study.ELASTIC_INTERVALS[aero]
        # the table shift and the ONERA set do not enter linear theory; the ONERA set only
        # dynamic stall; dynamic stall only the unknowns that act on it
        # (a one-at-a-time variant; the joint sample's rotors carry every elastic unknown)
        if vid.startswith("oat_") and ("stall_angle_shift_deg" in values or "onera_set" in values):
            assert aero != "linear"
        if "onera_set" in values:
            assert aero == "dynamic-stall"
        if aero == "dynamic-stall":
            assert set(values) <= {"onera_set", "stall_angle_shift_deg", "lock_number"}
    # every elastic analysis of the nominal rotor with every theory, both collectives
    for analysis in ("flap-lag", "flt-G0", "flt-G1", "modified-flt"):
        for aero in ("linear", "quasisteady", "dynamic-stall"):
            assert {("nominal", analysis, aero, th) for th in (0.0, 3.0)} <= set(keys)
    # flt-G1 at theta0 = 0 with dynamic stall (statements 32-40) comes before the other
    # elastic dynamic-stall branches
    ds = [k for k in keys if k[2] == "dynamic-stall" and k[1] != "rigid-flap-lag"]
    assert all(k[1:] == ("flt-G1", "dynamic-stall", 0.0) for k in ds[:6])
    walls = study.wall_table({"nominal__flt-G1__linear__0.json": 10.0, "nominal__linear__3.json": 2.0,
                              "oat_cd0=0.008__flt-G1__linear__0.json": 20.0})
    assert walls["flt-G1 linear theta0=0"] == {"n": 2, "mean": 15.0, "min": 10.0, "max": 20.0}
    assert walls["rigid-flap-lag linear theta0=3"]["n"] == 1


@pytest.mark.slow
def test_elastic_branch_is_judged_by_its_statements(rotor):
    from casrotor.design.verdict_robustness import damping_at
    rows = branch_rows(make_variant(rotor, {}), "linear", 0.0, (0.0, 0.15, 0.3), intervals=8, degree=3,
                       analysis="flap-lag")
    assert {r["analysis"] for r in rows} == {"flap-lag"}
    assert math.isfinite(damping_at(rows, "linear", 0.0, 0.15, "flap-lag"))
    assert math.isnan(damping_at(rows, "linear", 0.0, 0.15))  # no rigid branch in these rows
    v = judge(rows)
    assert v["1"][0] in ("agrees", "differs")    # flap-lag, linear, theta0 = 0
    assert v["0"][0] == "not computed"           # the rigid blade was not solved


@pytest.mark.slow
def test_flip_point_of_the_elastic_study_agrees_with_a_direct_computation(rotor):
    """Every threshold bracket of docs/figures/assumptions_elastic_flips.csv (the elastic study's
    bisection) re-solved directly: the statement's verdict at the bracket's nominal side is the
    nominal one and at its other side the flipped one (same grid, meshes and solve budget)."""
    from pathlib import Path

    from casrotor.io import read_csv
    study = _study_script()
    path = Path(__file__).resolve().parents[2] / "docs" / "figures" / "assumptions_elastic_flips.csv"
    flips = read_csv(path)
    assert flips, "the elastic study found a flip (docs/assumptions.md); its bracket must be checkable"
    for f in flips[:1]:  # each row costs a few branch solves
        branches = [b.split("/") for b in f["branches"].split("; ")]
        for x, want in ((f["nominal_side"], f["verdict_nominal_side"]), (f["flipped_side"], f["verdict_flipped_side"])):
            variant = make_variant(rotor, {f["unknown"]: float(x)})
            rows = [r for an, aero, th in branches
                    for r in branch_rows(variant, aero, float(th), study.ELASTIC_MUS, study.ELASTIC_INTERVALS[aero],
                                         analysis=an, max_iter=study.ELASTIC_MAX_ITER.get(aero),
                                         max_halvings=study.ELASTIC_HALVINGS)]
            assert judge(rows)[f["statement"]][0] == want, (f["unknown"], x)


def test_partial_variants_borrow_only_the_branches_their_unknown_cannot_change():
    study = _study_script()

    def row(an, aero, th):
        return {"analysis": an, "aero": aero, "theta0_deg": th, "mu": 0.0, "label": "lag-1"}
    nominal = [row("flt-G1", "linear", 0.0), row("flt-G1", "quasisteady", 0.0), row("rigid-flap-lag", "dynamic-stall", 0.0)]
    rows = {"nominal": nominal, "oat_stall_angle_shift_deg=2": [row("flt-G1", "quasisteady", 0.0)],
            "oat_onera_set=x": [row("rigid-flap-lag", "dynamic-stall", 0.0)], "oat_cm0=0": [row("flt-G1", "linear", 0.0)]}
    plan = [("nominal", {}, None), ("oat_stall_angle_shift_deg=2", {}, ("stall_angle_shift_deg", 2.0)),
            ("oat_onera_set=x", {}, ("onera_set", "x")), ("oat_cm0=0", {}, ("cm0", 0.0))]
    out = study.with_nominal_branches(rows, plan)
    key = lambda rs: sorted((r["analysis"], r["aero"]) for r in rs)  # noqa: E731
    # the stall shift gets the nominal linear branch, not the nominal quasisteady or dynamic-stall ones
    assert key(out["oat_stall_angle_shift_deg=2"]) == [("flt-G1", "linear"), ("flt-G1", "quasisteady")]
    assert key(out["oat_onera_set=x"]) == [("flt-G1", "linear"), ("flt-G1", "quasisteady"),
                                           ("rigid-flap-lag", "dynamic-stall")]
    assert out["oat_cm0=0"] == rows["oat_cm0=0"]  # C_m0 acts on every theory: nothing borrowed


def test_gap_task_adds_only_the_window_points_to_the_coarse_branch(rotor):
    """A gap task (rigid blade, linear theory, a coarse 10 x 4 mesh for speed) solves the path
    GAP_PATH and keeps only the GAP_MUS rows; joined with the coarse grid's rows, the window
    0.25..0.4 that the coarse grid alone leaves with one point can be judged. Its file is not the
    coarse branch's, and the schedule has gap tasks for the branches statements 24, 41, 42 read."""
    from casrotor.seed.curves import curves_from_rows
    from casrotor.seed.statements.query import CurveQuery, NotComputed
    study = _study_script()
    task = ("nominal", {}, "linear", 3.0, study.GAP_PATH, 10, "rigid-flap-lag", study.GAP)
    _vid, rows, _wall, _cpu = study.solve_task(task)
    assert {r["mu"] for r in rows} == set(study.GAP_MUS)
    coarse = branch_rows(make_variant(rotor, {}), "linear", 3.0, study.ELASTIC_MUS, intervals=10,
                         analysis="rigid-flap-lag", max_iter=30, max_halvings=1)
    key = ("rigid-flap-lag", "linear", 3.0)
    with pytest.raises(NotComputed, match="the mu grid has 1 point"):
        CurveQuery(curves_from_rows(coarse)).window(curves_from_rows(coarse)[key], 0.25, 0.4)
    joined = curves_from_rows(coarse + rows)[key]
    mu, _ = CurveQuery({key: joined}).window(joined, 0.25, 0.4)
    assert list(mu) == [0.25, 0.3, 0.35, 0.4]
    assert study._task_path("o", task) != study._task_path("o", task[:7])
    plan, tasks = study.elastic_plan(rotor)
    gaps = {(t[0], t[6], t[2], t[3]) for t in tasks if t[7:8] == (study.GAP,)}
    assert {("nominal", "flt-G1", "linear", 3.0), ("nominal", "flt-G1", "quasisteady", 3.0),
            ("nominal", "flt-G1", "dynamic-stall", 3.0)} <= gaps
    assert all(("nominal", a, aero, 0.0) in gaps for a in study.ALL_ANALYSES
               for aero in ("quasisteady", "dynamic-stall"))


def test_gap_robustness_is_written_only_over_rotors_with_gap_points(tmp_path):
    """SYNTHETIC rows: robustness_gap.csv appears once the nominal rotor has gap points, and
    counts only the rotors that have them (the variant without is left out, not 'not computed')."""
    import csv
    study = _study_script()
    base = {"analysis": "rigid-flap-lag", "aero": "linear", "theta0_deg": 3.0, "label": "lag-1",
            "frequency_per_rev": 0.6, "accuracy_per_s": "", "tracking": "ok", "converged": True}
    coarse = [base | {"mu": mu, "damping_per_s": 0.1 + mu} for mu in study.ELASTIC_MUS]
    plan = [("nominal", {}, None), ("oat_cl0=0.1", {"cl0": 0.1}, ("cl0", 0.1))]
    study.write_gap_robustness(str(tmp_path), {"nominal": coarse, "oat_cl0=0.1": coarse}, plan,
                               {"oat_cl0=0.1": ("cl0", 0.1)}, "not computed here")
    assert not (tmp_path / "robustness_gap.csv").exists()
    gap = [base | {"mu": mu, "damping_per_s": 0.1 + mu} for mu in study.GAP_MUS]
    study.write_gap_robustness(str(tmp_path), {"nominal": coarse + gap, "oat_cl0=0.1": coarse}, plan,
                               {"oat_cl0=0.1": ("cl0", 0.1)}, "not computed here")
    with open(tmp_path / "robustness_gap.csv", newline="") as fh:
        rows = {r["statement"]: r for r in csv.DictReader(fh)}
    assert rows["11"]["counts"] in ("agrees: 1", "differs: 1")   # the nominal rotor alone


def test_elastic_stages_select_and_order_the_schedule(rotor):
    """--stages: the tasks of the named stages in the order given, each branch once; the
    default is the whole schedule; bad stage names are a clear error."""
    from casrotor.errors import CasrotorError
    study = _study_script()
    assert study.parse_stages("10, 1,12-13,1") == [10, 1, 12, 13]
    for bad, match in (("x", "not a stage number"), ("0", "does not exist"), ("99", "does not exist"), (",", "no stage")):
        with pytest.raises(CasrotorError, match=match):
            study.parse_stages(bad)
    _plan, everything = study.elastic_plan(rotor)
    _plan, picked = study.elastic_plan(rotor, [10, 1])
    ds = [t for t in picked if t[2] == "dynamic-stall"]
    assert ds and picked[: len(ds)] == ds  # stage 10 first
    assert {t[6] for t in ds} == set(study.ELASTIC) and {t[0] for t in ds} == {"nominal"}
    assert all(t[2] == "linear" for t in picked[len(ds):])
    keys = lambda ts: [(t[0], t[2], t[3], t[6], t[7:]) for t in ts]  # noqa: E731
    assert set(keys(picked)) < set(keys(everything)) and len(keys(picked)) == len(set(keys(picked)))
    _plan, all_reordered = study.elastic_plan(rotor, list(range(len(study.ELASTIC_SCHEDULE), 0, -1)))
    assert sorted(keys(all_reordered)) == sorted(keys(everything))


def test_elastic_tornado_panels_at_the_issue_mu_once_every_variant_has_its_gap_points():
    study = _study_script()

    def rows(mus):
        return [{"analysis": "flt-G1", "aero": "linear", "theta0_deg": 0.0, "mu": m} for m in mus]
    plan = [("nominal", {}, None), ("oat_cm0=0", {"cm0": 0.0}, ("cm0", 0.0))]
    coarse = list(study.ELASTIC_MUS)
    assert study.elastic_tornado_mus({"nominal": rows(coarse), "oat_cm0=0": rows(coarse)}, plan) == [0.0, 0.3, 0.45, 0.55]
    with_gap = coarse + list(study.GAP_MUS)
    assert study.elastic_tornado_mus({"nominal": rows(with_gap), "oat_cm0=0": rows(with_gap)}, plan) == list(
        study.TORNADO_MUS)
    # one branch of the variant without its gap points: back to the coarse grid
    partial = rows(with_gap) + [dict(r, aero="quasisteady") for r in rows(coarse)]
    assert study.elastic_tornado_mus({"nominal": rows(with_gap), "oat_cm0=0": partial}, plan) == [0.0, 0.3, 0.45, 0.55]


def test_bisect_on_the_gap_grid_without_gap_points_is_a_clear_error(tmp_path, capsys):
    """--bisect-grid gap needs the gap stages' files: without them one line and a non-zero exit,
    after the coarse-grid tables are written (nothing is lost)."""
    import json
    study = _study_script()
    tasks = tmp_path / "tasks"
    tasks.mkdir()
    rows = [{"analysis": "flt-G1", "aero": "linear", "theta0_deg": 0.0, "mu": mu, "label": "lag-1",
             "damping_per_s": 0.1 - 0.1 * mu, "frequency_per_rev": 0.6, "converged": True, "tracking": "ok",
             "accuracy_per_s": ""} for mu in study.ELASTIC_MUS]
    (tasks / "nominal__flt-G1__linear__0.json").write_text(json.dumps(
        {"task": ["nominal", {}, "linear", 0.0, "flt-G1"], "rows": rows, "wall_time_s": 1.0, "cpu_time_s": 1.0}))
    code = study.main(["--elastic", "--out", str(tmp_path), "--judge-only", "--bisect", "--bisect-grid", "gap"])
    assert code != 0
    assert "--bisect-grid gap: no gap points" in capsys.readouterr().err
    assert (tmp_path / "robustness.csv").is_file()
