#!/usr/bin/env python3
"""`mpirun -np N buoy run` against the single-process run of the same scene
(tests/scenes/split_dam.json: 1,800 particles, about 1,000 WCSPH steps over an obstacle onto
a floating ball).

- The scalar reference path: N = 2, 3 and 4 write the same frames, probes, loads and body
  poses as one process, byte for byte (rank 0 gathers the fluid in the order one process holds it), and
  every particle (matched by id) has the same position, velocity, density and pressure.
- The SIMD path the machine picks: N = 2 and 3 (WCSPH) and 2 (DFSPH) write the same files,
  byte for byte, as one process (a candidate's lane in the SIMD sums depends on its cell's
  run alone: docs/parallel.md).
- Particles crossed between regions and the regions were rebalanced; no particle was lost or
  doubled (ids, every frame); the frames read back with VTK's reader.
- --resume with N = 2 from a checkpoint of N = 2 and of N = 3: the files byte for byte as
  one uninterrupted process's (scalar path). 2 processes x 2 threads: the frames to t = 0.1 s
  byte for byte as one process's.
- The diffused continuity density and the viscosity switch (their per-particle state travels
  with the particles), Müller's, CSF and Akinci's surface tension (the ghosts' densities,
  gradients and normals set from their owners'), DFSPH (the same iterations), impulse
  coupling, and a nozzle's new particles: N = 2 and 3, and a resume 3 -> 2, byte for byte as
  one process; the sinking ball (impulse coupling, 3,026 particles) on 2.
- --render on 2 processes draws the same PNG frames as one process, and output.probe_fps
  writes the same probes.csv, resumed or not (scalar path).
- Bad input, or what cannot run split (`buoy bench --scaling`): every process exits 2, one
  message; a blow-up: exit 3, one message. Ctrl-C to
  mpirun: the processes stop after the same step, the summary says "interrupted", the
  frames read back, and --resume on 3 processes finishes the run. A killed process: mpirun
  exits non-zero within 10 s.

Usage: mpi_split.py BUOY
"""
import glob
import json
import os
import signal
import subprocess
import sys
import tempfile
import time

import numpy as np

from mpi_checks import bitwise, check, command, environment, finish, read_frame, same_bytes

SCENE = "tests/scenes/split_dam.json"
TIMEOUT = 300
def run(buoy, processes, out, simd=None, scene=SCENE, extra=(), threads=1):
    p = subprocess.run(command(buoy, processes, [scene, "--out", out] + list(extra), simd, threads),
                       env=environment(simd), capture_output=True, text=True, timeout=TIMEOUT)
    if p.returncode != 0:
        print(p.stdout, p.stderr)
        raise SystemExit(f"FAIL: {processes} processes ({simd or 'best'} SIMD) exited "
                         f"{p.returncode}")
    return out


def frames(out):
    return sorted(glob.glob(os.path.join(out, "particles_*.vtu")))


def expect_split_as_one(buoy, tmp, name, scene, files_of, resume_at):
    """The scene on 2 and 3 processes, and on 3 to resume_at then resumed on 2, writes the
    files files_of(one process's run folder) names byte for byte as one process (scalar)."""
    tag = name.replace(" ", "_")
    one = run(buoy, 1, f"{tmp}/{tag}1", "scalar", scene=scene)
    names = files_of(one)
    for n in (2, 3):
        out = run(buoy, n, f"{tmp}/{tag}{n}", "scalar", scene=scene)
        equal = [f for f in names if same_bytes(f"{one}/{f}", f"{out}/{f}")]
        check(len(equal) == len(names), f"{name}: {n} processes, scalar path: {len(equal)} of "
              f"{len(names)} files byte for byte as one process's")
    out = run(buoy, 3, f"{tmp}/{tag}_resumed", "scalar", scene=scene,
              extra=["--duration", str(resume_at)])
    run(buoy, 2, out, "scalar", scene=scene, extra=["--resume"])
    equal = [f for f in names if same_bytes(f"{one}/{f}", f"{out}/{f}")]
    check(len(equal) == len(names), f"{name}: 3 processes to t = {resume_at} s, then --resume "
          f"on 2: {len(equal)} of {len(names)} files byte for byte as one process's whole run")


def main():
    buoy = sys.argv[1]
    with tempfile.TemporaryDirectory() as tmp:
        single = run(buoy, 1, f"{tmp}/scalar1", "scalar")
        reference = [read_frame(f) for f in frames(single)]
        particles = len(reference[0]["id"])
        check(len(reference) >= 10 and particles > 1000,
              f"one process: {len(reference)} frames of {particles} particles")

        for n in (2, 3, 4):
            out = run(buoy, n, f"{tmp}/scalar{n}", "scalar")
            split = [read_frame(f) for f in frames(out)]
            unique = all(len(np.unique(f["id"])) == len(f["id"]) == particles for f in split)
            check(len(split) == len(reference) and unique,
                  f"{n} processes: {len(split)} frames, each particle once in each")
            same = sum(bitwise(a, b) for a, b in zip(reference, split))
            check(same == len(reference),
                  f"{n} processes, scalar path: {same} of {len(reference)} frames bit for bit")
            names = [os.path.basename(f) for f in frames(single)] + [
                "particles.pvd", "probes.csv", "loads.csv", "container.vtu", "bodies.csv",
                "bodies.pvd"]
            equal = [f for f in names if same_bytes(f"{single}/{f}", f"{out}/{f}")]
            check(len(equal) == len(names),
                  f"{n} processes, scalar path: {len(equal)} of {len(names)} files byte for byte")
            summary = json.load(open(f"{out}/summary.json"))
            part = summary["partition"]
            check(summary["processes"] == n and len(part["particles_per_process"]) == n and
                  sum(part["particles_per_process"]) == particles,
                  f"{n} processes: the summary counts {part['particles_per_process']}")
            # Each process holds the walls near its region only, every wall somewhere.
            walls = part["boundary_particles_per_process"]
            check(min(walls) < summary["boundary_particles"] <= sum(walls),
                  f"{n} processes: {walls} of the scene's {summary['boundary_particles']} "
                  "boundary particles held")
            check(part["migrated_particles"] > 0 and part["rebalances"] > 0,
                  f"{n} processes: {part['migrated_particles']} particles crossed regions, "
                  f"{part['rebalances']} rebalances")

            if n == 2:
                files_of_run = names
        # Threads within each process too (the exchange sorts out and packs its particles on
        # them): 2 processes x 2 threads, to t = 0.1 s.
        out = run(buoy, 2, f"{tmp}/threads2", "scalar", extra=["--duration", "0.1"], threads=2)
        written = [os.path.basename(f) for f in frames(out)]
        equal = [f for f in written if same_bytes(f"{single}/{f}", f"{out}/{f}")]
        check(len(written) >= 3 and len(equal) == len(written),
              f"2 processes x 2 threads to t = 0.1 s, scalar path: {len(equal)} of "
              f"{len(written)} frames byte for byte as one process's")

        for first in (2, 3):
            out = run(buoy, first, f"{tmp}/resumed{first}", "scalar", extra=["--duration", "0.1"])
            run(buoy, 2, out, "scalar", extra=["--resume"])
            equal = [f for f in files_of_run if same_bytes(f"{single}/{f}", f"{out}/{f}")]
            check(len(equal) == len(files_of_run),
                  f"{first} processes to t = 0.1 s, then --resume on 2: {len(equal)} of "
                  f"{len(files_of_run)} files byte for byte as one process's whole run")

        # What the world carries beside the particles travels with them, ghosts included: the
        # diffused continuity density, the viscosity switch's alphas.
        for name, keys in (("diffused", {"density": "continuity", "density_diffusion": 0.1}),
                           ("switch", {"artificial_viscosity": {"model": "morris_monaghan1997"}}),
                           ("muller", {"surface_tension": 0.0728}),
                           ("csf", {"surface_tension": {"model": "csf", "sigma": 0.0728}}),
                           ("akinci", {"surface_tension": {"model": "akinci2013", "gamma": 1,
                                                           "adhesion": 1}}),
                           ("impulse", {})):
            scene = json.load(open(SCENE))
            scene["solver"].update(keys)
            if name == "impulse":
                scene["coupling"] = {"method": "impulse"}
            path = f"{tmp}/{name}.json"
            json.dump(scene, open(path, "w"))
            expect_split_as_one(buoy, tmp, name, path, lambda one: files_of_run, 0.1)

        # Without bodies, in a longer tank: a process holds the walls near its region and the
        # cell ranges of a window of the grid around it.
        scene = json.load(open(SCENE))
        del scene["bodies"]
        scene["container"]["max"][0] = 1.2
        scene["probes"][2]["position"][0] = 1.19
        windowed = f"{tmp}/windowed.json"
        json.dump(scene, open(windowed, "w"))
        expect_split_as_one(buoy, tmp, "windowed", windowed,
                            lambda one: [n for n in files_of_run if not n.startswith("bodies")],
                            0.1)
        for n in (2, 3):
            part = json.load(open(f"{tmp}/windowed{n}/summary.json"))["partition"]
            check(min(part["grid_cells_per_process"]) < part["grid_cells"],
                  f"windowed: {n} processes hold {part['grid_cells_per_process']} of the grid's "
                  f"{part['grid_cells']} cells")

        # DFSPH (its walls solving for their own pressure, the default): the ghosts' velocities
        # are set from their owners' before every rate pass of the solvers, and the warm starts
        # travel with the particles; the iterations are the single process's.
        scene = json.load(open(SCENE))
        scene["solver"]["method"] = "dfsph"
        dfsph = f"{tmp}/dfsph.json"
        json.dump(scene, open(dfsph, "w"))
        expect_split_as_one(buoy, tmp, "DFSPH", dfsph, lambda one: files_of_run, 0.1)
        one = json.load(open(f"{tmp}/DFSPH1/summary.json"))["dfsph"]
        summary = json.load(open(f"{tmp}/DFSPH3/summary.json"))
        three = summary["dfsph"]
        check(one == three and one["density_iterations_per_step"] > 1,
              f"DFSPH on 3 processes: the solvers' iterations per step and worst error as one "
              f"process's ({three} against {one})")
        # Its walls' warm starts meet in the whole set's, each process holding the walls near
        # its region only (and resumed above from the whole set's, as a checkpoint holds it).
        walls = summary["partition"]["boundary_particles_per_process"]
        check(max(walls) < summary["boundary_particles"] <= sum(walls),
              f"DFSPH on 3 processes: {walls} of the scene's {summary['boundary_particles']} "
              "boundary particles held")

        # Impulse coupling's contact sums over more than one of deterministic_sum's chunks of
        # particles: the sinking ball (scenes/sinking_ball.json) at a coarser spacing.
        scene = json.load(open("scenes/sinking_ball.json"))
        scene["solver"]["particle_spacing"] = 0.03
        scene["duration"] = 0.45
        scene["bodies"][0]["hold_until"] = 0.1
        sinking = f"{tmp}/sinking.json"
        json.dump(scene, open(sinking, "w"))
        one = run(buoy, 1, f"{tmp}/sinking1", "scalar", scene=sinking)
        two = run(buoy, 2, f"{tmp}/sinking2", "scalar", scene=sinking)
        names = [os.path.basename(f) for f in frames(one)] + ["particles.pvd", "bodies.csv"]
        equal = [f for f in names if same_bytes(f"{one}/{f}", f"{two}/{f}")]
        fallen = 0.25 - float(open(f"{one}/bodies.csv").read().splitlines()[-1].split(",")[3])
        check(len(read_frame(frames(one)[0])["id"]) > 2048 and fallen > 0.05 and
              len(equal) == len(names),
              f"the sinking ball (impulse coupling) on 2 processes: fell {fallen:.3f} m, "
              f"{len(equal)} of {len(names)} files byte for byte as one process's")

        # A nozzle (tests/scenes/small_dam.json, 300 particles poured over an obstacle): every
        # process makes its particles alike and keeps those in its own cells.
        def nozzle_files(one):
            written = frames(one)
            poured = len(read_frame(written[-1])["id"]) - len(read_frame(written[0])["id"])
            check(poured > 0, f"a nozzle, one process: {poured} particles poured")
            return [os.path.basename(f) for f in frames(one)] + [
                "particles.pvd", "probes.csv", "container.vtu"]
        expect_split_as_one(buoy, tmp, "a nozzle", "tests/scenes/small_dam.json", nozzle_files,
                            0.15)

        # output.probe_fps: rows from every step's values, gathered from near the probes.
        scene = json.load(open(SCENE))
        scene["output"]["probe_fps"] = 400
        often = f"{tmp}/probe_fps.json"
        json.dump(scene, open(often, "w"))
        one = run(buoy, 1, f"{tmp}/often1", "scalar", scene=often)
        two = run(buoy, 2, f"{tmp}/often2", "scalar", scene=often)
        rows = sum(1 for _ in open(f"{one}/probes.csv")) - 1
        check(rows > 100 and same_bytes(f"{one}/probes.csv", f"{two}/probes.csv"),
              f"output.probe_fps on 2 processes: probes.csv ({rows} rows) byte for byte as one "
              f"process's")
        resumed = run(buoy, 2, f"{tmp}/often_resumed", "scalar", scene=often,
                      extra=["--duration", "0.1"])
        run(buoy, 2, resumed, "scalar", scene=often, extra=["--resume"])
        check(same_bytes(f"{one}/probes.csv", f"{resumed}/probes.csv"),
              "output.probe_fps, 2 processes to t = 0.1 s, then --resume on 2: probes.csv byte "
              "for byte as one process's whole run")

        # --render: rank 0 draws the gathered fluid, the same picture as one process draws.
        render = ["--duration", "0.1", "--render-size", "96x64"]
        one = run(buoy, 1, f"{tmp}/render1", "scalar", extra=render + ["--render", f"{tmp}/png1"])
        two = run(buoy, 2, f"{tmp}/render2", "scalar", extra=render + ["--render", f"{tmp}/png2"])
        pictures = sorted(os.path.basename(f) for f in glob.glob(f"{tmp}/png1/frame_*.png"))
        drawn = [f for f in pictures if os.path.exists(f"{tmp}/png2/{f}") and
                 same_bytes(f"{tmp}/png1/{f}", f"{tmp}/png2/{f}")]
        count = len(glob.glob(f"{tmp}/png2/frame_*.png"))
        check(len(pictures) >= 3 and len(drawn) == len(pictures) == count,
              f"--render on 2 processes: {count} frames, {len(drawn)} of {len(pictures)} the "
              f"same bytes as one process's")

        # The SIMD path the machine picks: a candidate's lane depends on its run alone (the
        # arrays' front padding), so the sums round as one process's, WCSPH and DFSPH.
        for name, path in (("WCSPH", SCENE), ("DFSPH", dfsph), ("windowed", windowed)):
            best1 = run(buoy, 1, f"{tmp}/{name}best1", scene=path)
            names = [os.path.basename(f) for f in frames(best1)] + [
                "particles.pvd", "probes.csv", "loads.csv"] + (
                    ["bodies.csv"] if name != "windowed" else [])
            for n in ((2, 3) if name != "DFSPH" else (2,)):
                best = run(buoy, n, f"{tmp}/{name}best{n}", scene=path)
                equal = [f for f in names if same_bytes(f"{best1}/{f}", f"{best}/{f}")]
                check(len(equal) == len(names),
                      f"{name}, {n} processes, best SIMD: {len(equal)} of {len(names)} files "
                      f"byte for byte as one process's")

        # Bad input: what cannot run split yet is refused by every process, with one message.
        bench = ["mpirun", "--oversubscribe", "--bind-to", "none", "-np", "2", buoy, "bench",
                 "--scaling", "--particles", "1000", "--steps", "2", "--warmup", "0",
                 "--repeats", "1", "--quiet"]
        p = subprocess.run(bench, env=environment(), capture_output=True, text=True,
                           timeout=TIMEOUT)
        messages = [l for l in (p.stdout + p.stderr).splitlines() if l.startswith("buoy:")]
        check(p.returncode == 2 and len(messages) == 1 and "--scaling" in messages[0],
              f"buoy bench --scaling on 2 processes: exit {p.returncode}, messages {messages}")

        # A blow-up (a fixed step 50 times the stable one): found by every process at once.
        unstable = dict(scene)
        unstable["solver"] = dict(scene["solver"], method="wcsph",
                                  time_step={"mode": "fixed", "fixed": 0.01, "max": 0.01})
        unstable.pop("bodies", None)
        path = f"{tmp}/unstable.json"
        json.dump(unstable, open(path, "w"))
        p = subprocess.run(command(buoy, 2, [path, "--out", f"{tmp}/unstable"]),
                           env=environment(), capture_output=True, text=True, timeout=TIMEOUT)
        messages = [l for l in p.stderr.splitlines() if l.startswith("buoy:")]
        summary = json.load(open(f"{tmp}/unstable/summary.json"))
        check(p.returncode == 3 and len(messages) == 1 and "blew up" in messages[0] and
              summary["status"] == "blew_up",
              f"a blow-up on 2 processes: exit {p.returncode}, messages {messages}")

        # Ctrl-C to mpirun: it passes SIGTERM on, and every process stops after the same step.
        job = subprocess.Popen(command(buoy, 2, [SCENE, "--out", f"{tmp}/stopped",
                                                 "--duration", "60"]),
                               env=environment(), stdout=subprocess.DEVNULL,
                               stderr=subprocess.PIPE, text=True)
        deadline = time.time() + 60
        while time.time() < deadline and job.poll() is None and \
                len(frames(f"{tmp}/stopped")) < 5:
            time.sleep(0.2)
        job.send_signal(signal.SIGINT)
        try:
            _, err = job.communicate(timeout=60)
        except subprocess.TimeoutExpired:
            job.kill()
            err = ""
        summary = json.load(open(f"{tmp}/stopped/summary.json"))
        written = frames(f"{tmp}/stopped")
        last_frame = read_frame(written[-1])
        check(job.returncode not in (None, 0) and summary["status"] == "interrupted" and
              len(last_frame["id"]) == particles,
              f"Ctrl-C to mpirun: exit {job.returncode}, status {summary['status']}, "
              f"{len(written)} frames, the last of {len(last_frame['id'])} particles")
        stop_time = summary["simulated_seconds"]
        p = subprocess.run(command(buoy, 3, [SCENE, "--out", f"{tmp}/stopped", "--resume",
                                             "--duration", f"{stop_time + 0.1:.3f}"]),
                           env=environment(), capture_output=True, text=True, timeout=TIMEOUT)
        summary = json.load(open(f"{tmp}/stopped/summary.json"))
        check(p.returncode == 0 and summary["status"] == "completed" and
              summary["particles"] == particles,
              f"--resume on 3 processes after it: exit {p.returncode}, {summary['status']} at "
              f"t = {summary['simulated_seconds']:.3f} s")

        # A process killed mid-run: mpirun ends the others and exits non-zero.
        long_run = command(buoy, 2, [SCENE, "--out", f"{tmp}/killed", "--duration", "60"])
        job = subprocess.Popen(long_run, env=environment(), stdout=subprocess.DEVNULL,
                               stderr=subprocess.DEVNULL, start_new_session=True)
        ranks = []
        deadline = time.time() + 60
        while len(ranks) < 2 and time.time() < deadline and job.poll() is None:
            time.sleep(0.5)
            found = subprocess.run(["pgrep", "-f", "-s", str(job.pid), "buoy run"],
                                   capture_output=True, text=True).stdout.split()
            ranks = [int(r) for r in found if int(r) != job.pid]
        time.sleep(1.0)
        if len(ranks) >= 2:
            os.kill(ranks[-1], signal.SIGKILL)
            start = time.time()
            try:
                code = job.wait(timeout=30)
            except subprocess.TimeoutExpired:
                os.killpg(job.pid, signal.SIGKILL)
                code = None
            waited = time.time() - start
            check(code not in (None, 0) and waited < 10,
                  f"one of 2 processes killed: mpirun exited {code} after {waited:.1f} s")
        else:
            os.killpg(job.pid, signal.SIGKILL)
            check(False, f"the two processes of the long run were not found ({ranks})")

    return finish()


if __name__ == "__main__":
    sys.exit(main())
