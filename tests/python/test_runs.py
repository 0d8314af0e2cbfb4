"""Runs from Python: the same particles, bit for bit, as `buoy run`; two worlds with their own
threads and SIMD paths in one process; the GIL released while stepping; Ctrl-C; the writers."""
import os
import pathlib
import signal
import subprocess
import sys
import textwrap
import threading
import time

import numpy as np
import pytest

import buoy
from conftest import SMALL_BODIES, SMALL_DAM


def read_vtu(path):
    """Points and ids of one of buoy's .vtu frames, read by VTK's own reader."""
    vtk = pytest.importorskip("vtk")
    from vtk.util.numpy_support import vtk_to_numpy

    reader = vtk.vtkXMLUnstructuredGridReader()
    reader.SetFileName(str(path))
    reader.Update()
    grid = reader.GetOutput()
    points = vtk_to_numpy(grid.GetPoints().GetData())
    ids = vtk_to_numpy(grid.GetPointData().GetArray("id"))
    return points, ids


def run_like_the_command(scene, duration, threads, simd):
    """Steps as `buoy run` does: frame by frame, each frame's time reached exactly."""
    w = buoy.World(scene, threads=threads, simd=simd)
    frame_dt = 1.0 / scene.fps
    k = 1
    while w.time < duration - 1e-9:
        w.advance_to(min(duration, k * frame_dt))
        k += 1
    w.refresh()  # as a written frame
    return w


@pytest.mark.parametrize("scene_file", [SMALL_DAM, SMALL_BODIES])
def test_same_particles_as_buoy_run(tmp_path, buoy_cli, scene_file):
    simd = buoy.simd_paths()[2]  # the best target, named
    duration = 0.1
    subprocess.run([buoy_cli, "run", str(scene_file), "--duration", str(duration), "--threads",
                    "2", "--simd", simd, "--out", str(tmp_path), "--quiet"], check=True)
    frames = sorted(tmp_path.glob("particles_*.vtu"))
    points, ids = read_vtu(frames[-1])
    w = run_like_the_command(buoy.load_scene(scene_file), duration, 2, simd)
    assert w.simd == simd
    assert np.array_equal(ids, w.ids)
    assert np.array_equal(points[:, 0], w.x)
    assert np.array_equal(points[:, 1], w.y)
    assert np.array_equal(points[:, 2], w.z)


def test_two_worlds_with_their_own_threads_and_simd():
    paths = buoy.simd_paths()
    settings = [(1, "scalar"), (2, paths[2]), (2, paths[-1])]

    def alone(threads, simd):
        w = buoy.World(buoy.load_scene(SMALL_DAM), threads=threads, simd=simd)
        for _ in range(20):
            w.step()
        return w.x.copy(), w.vy.copy()

    expected = [alone(*s) for s in settings]
    assert not np.array_equal(expected[0][0], expected[1][0]), "scalar and SIMD round alike"
    worlds = [buoy.World(buoy.load_scene(SMALL_DAM), threads=t, simd=s) for t, s in settings]
    for _ in range(20):
        for w in worlds:
            w.step()
    for w, (t, s), (x, vy) in zip(worlds, settings, expected):
        assert w.threads == t and w.simd == (s if s != "auto" else paths[2])
        assert np.array_equal(w.x, x) and np.array_equal(w.vy, vy)


def test_another_thread_runs_while_advance_steps():
    w = buoy.World(buoy.load_scene(SMALL_DAM), threads=1)
    count = 0
    stop = threading.Event()

    def spin():
        nonlocal count
        while not stop.is_set():
            count += 1

    t = threading.Thread(target=spin)
    t.start()
    time.sleep(0.05)
    start_count, start = count, time.perf_counter()
    w.advance(0.1)
    elapsed = time.perf_counter() - start
    during = count - start_count
    stop.set()
    t.join()
    # With the GIL held the other thread would get at most a switch or two in; released, it
    # counts on beside the solver (millions a second on an idle core).
    assert elapsed > 0.05
    assert during > 20000, f"{during} counts in {elapsed:.2f} s of advance"


def test_ctrl_c_stops_advance_after_a_step(tmp_path):
    script = tmp_path / "long_run.py"
    script.write_text(textwrap.dedent(f"""
        import sys
        import buoy
        w = buoy.World(buoy.load_scene({str(SMALL_DAM)!r}), threads=1)
        w.step()
        print("started", flush=True)
        try:
            w.advance(1000.0)
            print("finished")
        except KeyboardInterrupt:
            t, steps = w.time, w.stats["steps"]
            w.step()  # the world is still valid
            assert w.stats["steps"] == steps + 1 and w.time > t
            print(f"interrupted at t = {{t:.4f}} s after {{steps}} steps")
    """))
    env = dict(os.environ)
    child = subprocess.Popen([sys.executable, str(script)], stdout=subprocess.PIPE, text=True,
                             env=env)
    assert child.stdout.readline().strip() == "started"
    time.sleep(1.0)
    child.send_signal(signal.SIGINT)
    out, _ = child.communicate(timeout=60)
    assert child.returncode == 0, out
    assert out.startswith("interrupted at t = "), out


def test_callback_may_stop_the_run():
    w = buoy.World(buoy.load_scene(SMALL_DAM))
    seen = []
    reached = w.advance(1.0, callback=lambda world: seen.append(world.time) or len(seen) < 5)
    assert not reached and len(seen) == 5 and w.stats["steps"] == 5
    assert w.advance_to(w.time + 0.005) is True


def test_bodies_probes_and_writers(tmp_path):
    w = buoy.World(buoy.load_scene(SMALL_BODIES), threads=2)
    series = buoy.FrameSeries(str(tmp_path), "particles")
    bodies_csv = buoy.BodyTable(str(tmp_path / "bodies.csv"))
    for k in range(3):
        w.advance_to(0.02 * k)
        series.write(w)
        bodies_csv.write(w)
    assert series.frames == 3
    assert (tmp_path / "particles.pvd").read_text().count("particles_0000") == 3
    rows = (tmp_path / "bodies.csv").read_text().splitlines()
    assert rows[0] == "time,name,x,y,z,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz" and len(rows) == 7
    ball, crate = w.bodies
    assert (ball.name, crate.name) == ("ball", "crate")
    assert ball.archimedes_draft == pytest.approx(0.05, abs=1e-6)
    assert ball.mass == pytest.approx(500 * 4 / 3 * np.pi * 0.05**3, rel=1e-5)
    w.write_vtu(str(tmp_path / "one.vtu"))
    points, ids = read_vtu(tmp_path / "one.vtu")
    assert len(points) == len(w)
    w.write_checkpoint(str(tmp_path / "state.bin"))
    again = buoy.World(buoy.load_scene(SMALL_BODIES), threads=2)
    again.read_checkpoint(str(tmp_path / "state.bin"))
    assert again.time == w.time and np.array_equal(again.x, w.x)
    dam = buoy.World(buoy.load_scene(SMALL_DAM))
    assert set(dam.probes()) == {"H_back", "P_wall"}
    assert dam.probes()["H_back"] == pytest.approx(0.3, abs=0.03)


UNSTABLE = {
    "solver": {"particle_spacing": 0.02, "speed_of_sound": 30,
               "time_step": {"mode": "fixed", "fixed": 0.01, "max": 0.01}},
    "container": {"min": [0, 0, 0], "max": [0.6, 0.5, 0.2]},
    "fluid": [{"box": {"min": [0, 0, 0], "max": [0.2, 0.3, 0.2]}}],
}


def test_a_diverging_run_raises_simulation_error():
    # A step ten times too long for the speed of sound: the run blows up within a second, from
    # advance (the GIL released) and from step alike, and says which key to change.
    w = buoy.World(UNSTABLE, threads=2)
    with pytest.raises(buoy.SimulationError, match=r"blew up at step \d+.*solver.time_step.fixed"):
        w.advance(1.0)
    assert isinstance(buoy.SimulationError("x"), RuntimeError)
    again = buoy.World(UNSTABLE)
    with pytest.raises(buoy.SimulationError):
        for _ in range(200):
            again.step()


def test_surface_tension_model_switches_live():
    """The live surface tension controls name a model as the scene file does; switched before
    the first step, the run is the one whose scene chose it."""
    def drop(tension):
        return {"solver": {"particle_spacing": 0.002, "viscosity": 0.05, "density": "summation",
                           "surface_tension": tension},
                "container": {"min": [0, 0, 0], "max": [0.03, 0.03, 0.03]},
                "fluid": [{"sphere": {"centre": [0.015, 0.008, 0.015], "radius": 0.006}}]}
    chosen = buoy.World(drop({"model": "akinci2013", "gamma": 5, "adhesion": 20}), threads=1)
    switched = buoy.World(drop({"model": "csf", "sigma": 0.07}), threads=1)
    switched.set_surface_tension(5.0, model="akinci2013")
    switched.set_adhesion(20.0)
    for _ in range(10):
        chosen.step()
        switched.step()
    assert np.array_equal(chosen.y, switched.y)
    with pytest.raises(buoy.SceneError, match='model must be .* \\(got "akinci"\\)'):
        switched.set_surface_tension(1.0, model="akinci")
