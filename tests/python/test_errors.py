"""Bad input never crashes: scenes from dicts and files, and bad options, raise
buoy.SceneError (a ValueError) whose message names the key and the value."""
import json

import pytest

import buoy
from conftest import SMALL_DAM

GOOD = json.loads(SMALL_DAM.read_text())


def deep(levels):
    d = cur = {}
    for _ in range(levels):
        cur["a"] = {}
        cur = cur["a"]
    return d


def with_solver(**keys):
    scene = json.loads(json.dumps(GOOD))
    scene["solver"].update(keys)
    return scene


# (what, scene, text the message must contain)
BAD_DICTS = [
    ("spacing not a number", with_solver(particle_spacing="x"), "solver.particle_spacing"),
    ("spacing negative", with_solver(particle_spacing=-0.01), "solver.particle_spacing"),
    ("spacing zero", with_solver(particle_spacing=0), "solver.particle_spacing"),
    ("gravity of words", with_solver(gravity=[0, "down", 0]), "solver.gravity"),
    ("gravity NaN", with_solver(gravity=[0, float("nan"), 0]), "solver.gravity[1]"),
    ("gravity of two", with_solver(gravity=[0, -9.81]), "solver.gravity"),
    ("unknown method", with_solver(method="magic"), "solver.method"),
    ("unknown kernel", with_solver(kernel="gauss"), "solver.kernel"),
    ("viscosity infinite", with_solver(viscosity=float("inf")), "solver.viscosity"),
    ("negative duration", {**GOOD, "duration": -1}, "duration"),
    ("container inside out", {**GOOD, "container": {"min": [0, 0, 0], "max": [-1, 1, 1]}},
     "container"),
    ("fluid not a list", {**GOOD, "fluid": "water"}, "fluid"),
    ("fluid box without max", {**GOOD, "fluid": [{"box": {"min": [0, 0, 0]}}]}, "fluid[0].box"),
    ("fluid box of an object", {**GOOD, "fluid": [{"box": object()}]}, "fluid[0].box"),
    ("body of an unknown shape", {**GOOD, "bodies": [{"shape": "cone"}]}, "bodies[0]"),
    ("probe of an unknown type",
     {**GOOD, "probes": [{"name": "t", "type": "temperature", "position": [0.1, 0.1]}]},
     "probes[0].type"),
    ("output fps zero", {**GOOD, "output": {"fps": 0}}, "output.fps"),
    ("a key not a string", {**GOOD, "solver": {1: 2}}, "key 1"),
    ("nested too deep", deep(100000), "nested deeper than 256"),
    ("a nozzle of no radius", {**GOOD, "emitters": [{**GOOD["emitters"][0], "radius": 0}]},
     "emitters[0].radius"),
]


@pytest.mark.parametrize("what,scene,key", BAD_DICTS, ids=[b[0] for b in BAD_DICTS])
def test_bad_dict_scene_raises_scene_error_naming_the_key(what, scene, key):
    with pytest.raises(buoy.SceneError) as e:
        buoy.World(scene)
    assert isinstance(e.value, ValueError)
    assert key in str(e.value), f"{what}: {e.value}"


def as_json_file(scene):
    try:
        return json.dumps(scene, allow_nan=False)
    except (TypeError, ValueError, RecursionError):
        return None  # no JSON file can hold it: the dict cases only


# Those a JSON file holds as they are (not an int key, which a file holds as a string).
FILE_CASES = [b for b in BAD_DICTS
              if as_json_file(b[1]) is not None and json.loads(as_json_file(b[1])) == b[1]]


@pytest.mark.parametrize("what,scene,key", FILE_CASES, ids=[b[0] for b in FILE_CASES])
def test_bad_scene_file_raises_scene_error_naming_file_and_key(tmp_path, what, scene, key):
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(scene))
    with pytest.raises(buoy.SceneError) as e:
        buoy.World(buoy.load_scene(path))
    assert str(path) in str(e.value) and key in str(e.value), str(e.value)


def test_files_that_are_no_scenes(tmp_path):
    with pytest.raises(buoy.SceneError, match="cannot open"):
        buoy.load_scene(tmp_path / "missing.json")
    broken = tmp_path / "broken.json"
    broken.write_text('{"solver": {')
    with pytest.raises(buoy.SceneError, match="broken.json"):
        buoy.load_scene(broken)
    with pytest.raises(buoy.SceneError, match="expected a buoy.Scene, a dict or a path"):
        buoy.World(42)


def test_bad_options():
    scene = buoy.load_scene(SMALL_DAM)
    with pytest.raises(buoy.SceneError, match="WorldOptions.simd: 'avx9000'"):
        buoy.World(scene, simd="avx9000")
    with pytest.raises(buoy.SceneError, match="WorldOptions.threads"):
        buoy.World(scene, threads=-1)
    with pytest.raises(buoy.SceneError, match="memory budget"):
        buoy.World(scene, memory_budget=1e4)
    with pytest.raises(TypeError):
        buoy.World(scene, threads="two")
    w = buoy.World(scene)
    with pytest.raises(IndexError):
        w.drop_body(0, (0, 0, 0))
    with pytest.raises(buoy.SceneError, match="radius"):
        w.push_fluid((0, 0, 0), 0.0, (1, 0, 0))
