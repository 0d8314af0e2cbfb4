"""What the tests of `mpirun -np N buoy run` share (mpi_split.py, mpi_pieces.py,
mpi_physics.py): their checks and verdict, Open MPI's environment, and the command line."""
import os

failures = []


def check(condition, what):
    print(("ok:   " if condition else "FAIL: ") + what)
    if not condition:
        failures.append(what)


def finish():
    """The script's exit status, after saying how its checks went."""
    if failures:
        print(f"{len(failures)} checks failed")
        return 1
    print("all checks passed")
    return 0


def environment(simd=None):
    """The environment for buoy under mpirun: BUOY_SIMD set to `simd`, or unset."""
    env = dict(os.environ)
    # CI runs as root; Open MPI refuses that unless told twice.
    env["OMPI_ALLOW_RUN_AS_ROOT"] = "1"
    env["OMPI_ALLOW_RUN_AS_ROOT_CONFIRM"] = "1"
    # More processes than cores (and the suite's other tests beside them): a process waiting
    # for a message gives its core away instead of spinning.
    env["OMPI_MCA_mpi_yield_when_idle"] = "1"
    env.pop("BUOY_SIMD", None)
    if simd:
        env["BUOY_SIMD"] = simd
    return env


def command(buoy, processes, args, simd=None, threads=1):
    """`buoy run ARGS` on `threads` threads a process, under mpirun for more than one."""
    cmd = [buoy, "run"] + list(args) + ["--quiet", "--threads", str(threads)]
    if processes > 1:
        launcher = ["mpirun", "--oversubscribe", "--bind-to", "none", "-np", str(processes)]
        if simd:
            launcher += ["-x", "BUOY_SIMD"]
        if threads > 1:
            # More threads than cores: a thread waiting at a barrier sleeps instead of spinning.
            launcher += ["-x", "OMP_WAIT_POLICY=passive"]
        cmd = launcher + cmd
    return cmd


def same_bytes(a, b):
    with open(a, "rb") as fa, open(b, "rb") as fb:
        return fa.read() == fb.read()


def frame_fields(grid):
    """A frame's particles, sorted by id: id, x (positions), velocity, density, pressure."""
    import numpy as np
    from vtk.util.numpy_support import vtk_to_numpy
    ids = vtk_to_numpy(grid.GetPointData().GetArray("id"))
    order = np.argsort(ids, kind="stable")
    fields = {"id": ids[order], "x": vtk_to_numpy(grid.GetPoints().GetData())[order]}
    for name in ("velocity", "density", "pressure"):
        fields[name] = vtk_to_numpy(grid.GetPointData().GetArray(name))[order]
    return fields


def read_frame(path):
    """A .vtu frame's particles (frame_fields), read by VTK's reader."""
    import vtk
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(path)
    r.Update()
    return frame_fields(r.GetOutput())


def bitwise(a, b):
    """Whether two frames (frame_fields) hold the same particles, bit for bit."""
    import numpy as np
    return len(a["id"]) == len(b["id"]) and all(
        np.array_equal(a[k], b[k]) for k in ("id", "x", "velocity", "density", "pressure"))
