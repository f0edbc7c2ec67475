"""The on-disk cache of compiled CasADi code (rvcomp.models.jit) and the integrators on it."""

import os
import pathlib
import subprocess
import sys
import textwrap
import warnings

import casadi as ca
import numpy as np
import pytest

from rvcomp.models import jit, trajectory
from rvcomp.models.integration import IntegratorSettings, build_integrator

pytestmark = pytest.mark.skipif(jit.c_compiler() is None, reason="needs a C compiler")


def small_function(name="jit_test_f"):
    x = ca.SX.sym("x", 3)
    return ca.Function(name, [x], [ca.vertcat(ca.sin(x[0]) * x[1], ca.exp(x[2]) / (1 + x[0]**2))])


@pytest.fixture
def cache(tmp_path, monkeypatch):
    """An empty cache folder, a fresh in-process registry, and a count of compilations."""
    monkeypatch.setenv("RVCOMP_CACHE_DIR", str(tmp_path))
    monkeypatch.delenv("RVCOMP_JIT", raising=False)
    monkeypatch.setattr(jit, "_LOADED", {})
    monkeypatch.setattr(jit, "_WARNED", set())
    compiled = []
    real = jit._compile

    def counting(source, target, compiler):
        compiled.append(target)
        return real(source, target, compiler)

    monkeypatch.setattr(jit, "_compile", counting)
    return tmp_path / "jit", compiled


def libraries(folder):
    return sorted(p.name for p in folder.glob("*.so"))


def test_compiles_once_and_loads_after(cache):
    folder, compiled = cache
    f = small_function()
    source = jit.generate_source([f], "jit_test")
    first = jit.load_functions(source, "jit_test", [f.name()])
    assert len(compiled) == 1 and len(libraries(folder)) == 1
    stamp = (folder / libraries(folder)[0]).stat().st_mtime_ns
    # A later process: nothing loaded in memory, the library on disk.
    jit._LOADED.clear()
    second = jit.load_functions(source, "jit_test", [f.name()])
    assert len(compiled) == 1
    assert (folder / libraries(folder)[0]).stat().st_mtime_ns == stamp
    x = np.array([0.3, -1.2, 0.7])
    np.testing.assert_array_equal(np.asarray(first[f.name()](x)), np.asarray(second[f.name()](x)))


def test_different_code_gets_its_own_library(cache):
    folder, compiled = cache
    for name in ("jit_test_a", "jit_test_b"):
        f = small_function(name)
        jit.load_functions(jit.generate_source([f], name), name, [name])
    assert len(compiled) == 2 and len(libraries(folder)) == 2


def test_compiled_code_equals_the_virtual_machine_to_round_off(cache, paper_case):
    model = trajectory.trajectory_model("flat", "us76")
    x, p, s = ca.SX.sym("x", 14), ca.SX.sym("p", 26), ca.SX.sym("s")
    rhs = ca.Function("jit_test_rhs", [x, p, s], [model.rhs(x, p, s)])
    compiled = jit.load_functions(jit.generate_source([rhs], "jit_test_rhs"), "jit_test_rhs",
                                  ["jit_test_rhs"])["jit_test_rhs"]
    rng = np.random.default_rng(1)
    params = trajectory.trajectory_parameters(paper_case)
    x0 = np.asarray(model.entry_state(params), dtype=float).ravel() / trajectory.STATE_SCALE
    for _ in range(20):
        state = x0 * (1 + 0.1 * rng.standard_normal(14))
        sigma = rng.uniform(0, 1)
        vm = np.asarray(rhs(state, params, sigma)).ravel()
        c = np.asarray(compiled(state, params, sigma)).ravel()
        # The same operations in the same order without fast-math: measured equal to the bit.
        np.testing.assert_allclose(c, vm, rtol=1e-14, atol=1e-300)


def test_compiled_cvodes_integrates_like_the_virtual_machine(cache, paper_case):
    p = trajectory.trajectory_parameters(paper_case)
    x, q, t = ca.SX.sym("x", 14), ca.SX.sym("p", 26), ca.SX.sym("t")
    model = trajectory.trajectory_model("flat", "us76")
    dae = {"x": x, "p": q, "t": t, "ode": model.rhs(x, q, t)}
    x0 = np.asarray(model.entry_state(p), dtype=float).ravel() / trajectory.STATE_SCALE
    results = {}
    for jit_on in (True, False):
        integrator = build_integrator("jit_test_cvodes", dae, [1.0],
                                      IntegratorSettings(rtol=1e-8, atol=1e-8, jit=jit_on))
        results[jit_on] = np.asarray(integrator(x0=x0, p=p)["xf"]).ravel()
        oracle = integrator.get_function("dae").class_name()
        assert oracle == ("External" if jit_on else "SXFunction")
    # Identical step sequences and right-hand sides: measured equal to the bit.
    np.testing.assert_allclose(results[True], results[False], rtol=1e-12, atol=1e-15)


def test_a_corrupt_library_is_compiled_again(cache):
    folder, compiled = cache
    f = small_function()
    source = jit.generate_source([f], "jit_test")
    jit.load_functions(source, "jit_test", [f.name()])
    library = folder / libraries(folder)[0]
    # Corrupted on disk as a file of another run would be: a new file in its place (writing
    # into the mapped one would crash this process, which has it loaded).
    broken = folder / "broken"
    broken.write_bytes(b"not a shared library")
    os.replace(broken, library)
    jit._LOADED.clear()
    loaded = jit.load_functions(source, "jit_test", [f.name()])
    assert len(compiled) == 2
    x = np.array([0.3, -1.2, 0.7])
    np.testing.assert_allclose(np.asarray(loaded[f.name()](x)), np.asarray(f(x)), rtol=1e-14)


def test_no_compiler_warns_once_and_runs_the_virtual_machine(cache, monkeypatch, paper_case):
    monkeypatch.setenv("CC", "/nonexistent/cc")
    assert jit.c_compiler() is None
    x, q, t = ca.SX.sym("x", 14), ca.SX.sym("p", 26), ca.SX.sym("t")
    model = trajectory.trajectory_model("flat", "us76")
    dae = {"x": x, "p": q, "t": t, "ode": model.rhs(x, q, t)}
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        adams = build_integrator("jit_test_nocc", dae, [1.0], IntegratorSettings())
        dop853 = build_integrator("jit_test_nocc", dae, [1.0],
                                  IntegratorSettings(method="dop853", rtol=1e-7, atol=1e-7))
    runtime = [w for w in caught if issubclass(w.category, RuntimeWarning)]
    assert len(runtime) == 1 and "no C compiler" in str(runtime[0].message)
    assert adams.get_function("dae").class_name() == "SXFunction"
    # DOP853 falls back to CVODES Adams (tolerances tightened tenfold) on the VM.
    assert dop853.class_name() == "CvodesInterface"
    assert not cache[1]


def test_jit_can_be_turned_off(cache, monkeypatch):
    monkeypatch.setenv("RVCOMP_JIT", "0")
    f = small_function()
    assert jit.load_functions(jit.generate_source([f], "jit_test"), "jit_test", [f.name()]) is None
    assert not cache[1]


def test_without_a_cache_folder_the_library_lives_in_a_temporary_folder(monkeypatch):
    monkeypatch.setenv("RVCOMP_CACHE_DIR", "")
    monkeypatch.setattr(jit, "_LOADED", {})
    f = small_function("jit_test_nocache")
    source = jit.generate_source([f], "jit_test_nocache")
    library = jit.compiled_library(source, "jit_test_nocache")
    assert library is not None and library.exists()
    assert library.parent == jit._PROCESS_FOLDER[0]


CONCURRENT = textwrap.dedent("""
    import sys, time
    import casadi as ca
    from rvcomp.models import jit
    x = ca.SX.sym("x", 3)
    f = ca.Function("jit_test_race", [x], [ca.sin(x) * ca.cos(x[0])])
    source = jit.generate_source([f], "jit_test_race")
    while time.time() < float(sys.argv[1]):
        time.sleep(0.001)
    loaded = jit.load_functions(source, "jit_test_race", ["jit_test_race"])
    print(float(loaded["jit_test_race"]([0.1, 0.2, 0.3])[2]))
""")


@pytest.mark.slow
def test_two_processes_compiling_the_same_code_at_once(tmp_path):
    env = dict(os.environ, RVCOMP_CACHE_DIR=str(tmp_path))
    env["PYTHONPATH"] = os.pathsep.join([str(pathlib.Path(__file__).resolve().parents[2])]
                                        + env.get("PYTHONPATH", "").split(os.pathsep))
    import time
    start = str(time.time() + 3.0)  # both past their imports, then compiling together
    runs = [subprocess.Popen([sys.executable, "-c", CONCURRENT, start], env=env,
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
            for _ in range(2)]
    outputs = [run.communicate(timeout=300) for run in runs]
    assert all(run.returncode == 0 for run in runs), [err for _, err in outputs]
    expected = np.sin(0.3) * np.cos(0.1)
    assert all(float(out) == pytest.approx(expected, rel=1e-15) for out, _ in outputs)
    # One whole library, no temporary file left behind.
    assert [p.name for p in (tmp_path / "jit").iterdir()] == libraries(tmp_path / "jit")
    assert len(libraries(tmp_path / "jit")) == 1


def test_an_unwritable_cache_folder_compiles_for_the_process(cache, tmp_path, monkeypatch):
    blocked = tmp_path / "blocked"
    blocked.write_text("a file where the cache folder would be")
    monkeypatch.setenv("RVCOMP_CACHE_DIR", str(blocked))
    f = small_function("jit_test_blocked")
    loaded = jit.load_functions(jit.generate_source([f], "jit_test_blocked"), "jit_test_blocked",
                                [f.name()])
    assert loaded is not None and len(cache[1]) == 2  # tried the cache folder, then the process's
    x = np.array([0.3, -1.2, 0.7])
    np.testing.assert_allclose(np.asarray(loaded[f.name()](x)), np.asarray(f(x)), rtol=1e-14)
