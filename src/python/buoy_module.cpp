// The Python module `buoy` (pybind11): scenes, the World with numpy views of its particle
// arrays, bodies, probes, statistics, the live controls and the writers, over the public C++
// API (include/buoy/). Stepping releases the GIL; Ctrl-C in a long advance stops after the
// current step and raises KeyboardInterrupt, the world left valid.
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <cmath>
#include <csignal>
#include <optional>
#include <string>
#include <vector>

#include <buoy/buoy.hpp>

#include "io/progress.hpp"

namespace py = pybind11;

namespace {

// A Python World: the C++ World and the count of numpy views of its arrays still alive. While
// any is, the world keeps its arrays in place (World::keep_arrays_in_place), so that a view
// taken before a step shows the state after it, never scratch or freed memory.
struct PyWorld {
    buoy::World world;
    int live_views = 0;

    PyWorld(const buoy::WorldDef& scene, const buoy::WorldOptions& options)
        : world(scene, options) {}

    // Before anything that may move the arrays.
    void refuse_if_viewed(const char* what) const {
        if (live_views > 0)
            throw py::buffer_error(std::string(what) + " may move the particle arrays while " +
                                   std::to_string(live_views) +
                                   " numpy view(s) of them are alive: delete the views "
                                   "first (or copy them: np.array(view))");
    }
    void before_steps() { world.keep_arrays_in_place(live_views > 0); }
};

// The base object of a view: holds the world alive and counts the view.
struct ViewKeeper {
    py::object owner;  // the Python World
    PyWorld* world;
    ViewKeeper(py::object o, PyWorld* w) : owner(std::move(o)), world(w) { ++world->live_views; }
    ~ViewKeeper() { --world->live_views; }
    ViewKeeper(const ViewKeeper&) = delete;
    ViewKeeper& operator=(const ViewKeeper&) = delete;
};

template <class T>
py::array read_only_view(py::object self, std::span<const T> (buoy::World::*array)() const) {
    PyWorld& w = self.cast<PyWorld&>();
    w.world.keep_arrays_in_place(true);  // before the pointer is taken: room for every particle
    const std::span<const T> data = (w.world.*array)();
    py::object keeper = py::cast(new ViewKeeper(self, &w), py::return_value_policy::take_ownership);
    py::array view(py::dtype::of<T>(), {data.size()}, {sizeof(T)}, data.data(), keeper);
    py::detail::array_proxy(view.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
    return view;
}

// An (N, 3) copy of three component arrays.
py::array_t<float> stacked(std::span<const float> a, std::span<const float> b,
                           std::span<const float> c) {
    py::array_t<float> out({a.size(), size_t(3)});
    auto m = out.mutable_unchecked<2>();
    for (size_t i = 0; i < a.size(); ++i) m(i, 0) = a[i], m(i, 1) = b[i], m(i, 2) = c[i];
    return out;
}

py::tuple vec3(glm::vec3 v) {
    return py::make_tuple(v.x, v.y, v.z);
}
py::tuple dvec3(glm::dvec3 v) {
    return py::make_tuple(v.x, v.y, v.z);
}

// A surface tension model by its scene-file name (solver.surface_tension.model).
buoy::SurfaceTensionModel surface_tension_model(const std::string& name) {
    if (const auto model = buoy::surface_tension_model_named(name)) return *model;
    throw buoy::SceneError(
        "set_surface_tension: model must be \"csf\", \"akinci2013\" or "
        "\"muller2003\" (got \"" +
        name + "\")");
}

// Ctrl-C while the GIL is released: Python's own handler cannot run then, so a handler of our
// own notes it for the stepping loop, which stops after the current step. Installed only on
// the main thread (where Python receives signals), put back after the run.
std::atomic<bool> g_interrupted{false};
extern "C" void note_interrupt(int) {
    g_interrupted.store(true);
}

class InterruptScope {
  public:
    InterruptScope() {
        g_interrupted.store(false);
        py::object threading = py::module_::import("threading");
        active_ = threading.attr("current_thread")().is(threading.attr("main_thread")());
        if (active_) previous_ = std::signal(SIGINT, note_interrupt);
    }
    ~InterruptScope() {
        if (active_) std::signal(SIGINT, previous_);
    }
    bool interrupted() const { return g_interrupted.load(); }

  private:
    bool active_ = false;
    void (*previous_)(int) = SIG_DFL;
};

// World.advance_to's loop: the GIL released while stepping, a progress bar on request, a
// Python callback after each step when given (with the GIL), and Ctrl-C noted.
bool advance(PyWorld& w, double t, bool progress, const py::object& callback) {
    w.before_steps();
    InterruptScope interrupts;
    const double start = w.world.time();
    std::optional<buoy::Progress> bar;
    if (progress) bar.emplace(buoy::Progress::detect(false), std::max(0.0, t - start));
    bool reached = false;
    bool stopped = false;
    {
        py::gil_scoped_release release;
        reached = w.world.advance_to(t, [&](const buoy::World& world) {
            if (bar) bar->update(world.time() - start, world.stats().steps, world.size());
            if (!callback.is_none()) {
                py::gil_scoped_acquire acquire;
                if (!py::bool_(callback(py::cast(w, py::return_value_policy::reference)))) {
                    stopped = true;
                    return false;
                }
            }
            return !interrupts.interrupted();
        });
    }
    if (bar) bar->finish(w.world.time() - start, w.world.stats().steps, w.world.size());
    if (interrupts.interrupted() && !stopped && !reached) {
        PyErr_SetNone(PyExc_KeyboardInterrupt);
        throw py::error_already_set();
    }
    return reached;
}

// The first value of a dict scene that JSON cannot hold, as "key.path: what", or nothing: a
// key that is not a string, a number that is not finite, an object of another type, or
// nesting deeper than buoy::kMaxSceneNesting (a loop, not a recursion, walks it).
std::optional<std::string> first_non_json_value(const py::handle& scene) {
    struct Item {
        py::handle value;
        std::string path;
        size_t depth;
    };
    std::vector<Item> pending{{scene, "", 0}};
    while (!pending.empty()) {
        const Item item = pending.back();
        pending.pop_back();
        const std::string where = item.path.empty() ? "scene" : item.path;
        const py::handle v = item.value;
        const bool container = py::isinstance<py::dict>(v) || py::isinstance<py::list>(v) ||
                               py::isinstance<py::tuple>(v);
        if (container && item.depth + 1 > buoy::kMaxSceneNesting)
            return where + ": dicts and lists nested deeper than " +
                   std::to_string(buoy::kMaxSceneNesting) + " levels";
        if (py::isinstance<py::dict>(v)) {
            for (const auto& [key, value] : py::reinterpret_borrow<py::dict>(v)) {
                if (!py::isinstance<py::str>(key))
                    return where + ": key " + std::string(py::repr(key)) + " is not a string";
                const std::string name = key.cast<std::string>();
                pending.push_back(
                    {value, item.path.empty() ? name : item.path + "." + name, item.depth + 1});
            }
        } else if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
            const py::sequence list = py::reinterpret_borrow<py::sequence>(v);
            for (size_t i = 0; i < list.size(); ++i)
                pending.push_back({list[i], where + "[" + std::to_string(i) + "]", item.depth + 1});
        } else if (py::isinstance<py::float_>(v)) {
            if (!std::isfinite(v.cast<double>()))
                return where + ": " + std::string(py::repr(v)) + " is not a finite number";
        } else if (!(v.is_none() || py::isinstance<py::bool_>(v) || py::isinstance<py::int_>(v) ||
                     py::isinstance<py::str>(v))) {
            return where + ": a value of type " +
                   std::string(py::str(v.get_type().attr("__name__"))) + " is not JSON";
        }
    }
    return std::nullopt;
}

buoy::WorldDef scene_from(const py::object& scene) {
    if (py::isinstance<buoy::WorldDef>(scene)) return scene.cast<buoy::WorldDef>();
    if (py::isinstance<py::dict>(scene)) {
        if (const auto bad = first_non_json_value(scene))
            throw buoy::SceneError("scene dict: " + *bad);
        const std::string text =
            py::module_::import("json").attr("dumps")(scene).cast<std::string>();
        return buoy::parse_scene(text, "scene dict");
    }
    if (py::isinstance<py::str>(scene) || py::hasattr(scene, "__fspath__"))
        return buoy::load_scene(py::str(py::module_::import("os").attr("fspath")(scene)));
    throw buoy::SceneError("scene: expected a buoy.Scene, a dict or a path, not " +
                           std::string(py::str(scene.get_type().attr("__name__"))));
}

py::dict stats_dict(const buoy::RunStats& s) {
    py::dict d;
    d["steps"] = s.steps;
    d["particles_lost"] = s.particles_lost;
    d["mean_neighbours"] = s.mean_neighbours;
    d["mean_density_error"] = s.mean_density_error;
    d["max_density_error"] = s.max_density_error;
    d["time_step_min"] = s.time_step_min;
    d["time_step_max"] = s.time_step_max;
    d["density_iterations"] = s.density_iterations;
    d["divergence_iterations"] = s.divergence_iterations;
    d["container_impulse"] = dvec3(s.container_impulse);
    return d;
}

}  // namespace

PYBIND11_MODULE(buoy, m) {
    m.doc() =
        "Buoy: SPH fluid simulation with two-way rigid-body coupling.\n\n"
        "    import buoy\n"
        "    w = buoy.World(buoy.load_scene('scenes/ball_drop.json'), threads=2)\n"
        "    w.advance(1.0, progress=True)\n"
        "    w.y            # the particles' heights: a read-only numpy view, no copy\n"
        "    w.bodies[0].draft, w.bodies[0].archimedes_draft\n\n"
        "Scenes are JSON files (docs/scene-format.md), JSON text, or dicts of the same keys.";
    m.attr("__version__") = BUOY_VERSION_STRING;

    py::register_exception<buoy::SceneError>(m, "SceneError", PyExc_ValueError);
    m.attr("SceneError").attr("__doc__") =
        "Bad input: the message names the file (or 'scene dict'), the key path and the value.";
    py::register_exception<buoy::SimulationError>(m, "SimulationError", PyExc_RuntimeError);
    m.attr("SimulationError").attr("__doc__") =
        "The run diverged; the message says where and what to change.";

    py::class_<buoy::WorldDef>(m, "Scene",
                               "A scene as read from a file or text: pass it to World. Its "
                               "keys are those of docs/scene-format.md.")
        .def_property_readonly(
            "source", [](const buoy::WorldDef& d) { return d.source; },
            "The file (or 'scene dict') it came from.")
        .def_property_readonly(
            "duration", [](const buoy::WorldDef& d) { return d.duration; },
            "The scene's duration [s].")
        .def_property_readonly(
            "method", [](const buoy::WorldDef& d) { return d.solver.method; },
            "'wcsph' or 'dfsph'.")
        .def_property_readonly(
            "particle_spacing", [](const buoy::WorldDef& d) { return d.solver.particle_spacing; },
            "solver.particle_spacing [m].")
        .def_property_readonly(
            "fps", [](const buoy::WorldDef& d) { return d.output.fps; },
            "output.fps: frames per simulated second.")
        .def("__repr__", [](const buoy::WorldDef& d) {
            return "<buoy.Scene " + d.source + ": " + d.solver.method + ", spacing " +
                   std::to_string(d.solver.particle_spacing) + " m, " +
                   std::to_string(d.fluid.size()) + " fluid block(s), " +
                   std::to_string(d.bodies.size()) + " body(ies)>";
        });

    m.def(
        "load_scene", [](const py::object& path) { return scene_from(py::str(path)); },
        py::arg("path"), "Reads a scene file. Raises SceneError naming the file, key and value.");
    m.def("parse_scene", &buoy::parse_scene, py::arg("text"), py::arg("name") = "scene text",
          "Parses a scene's JSON text; `name` names it in messages. Raises SceneError.");
    m.def(
        "builtin_scene",
        [](const std::string& name) {
            const std::optional<std::string> json = buoy::builtin_scene_json(name);
            if (!json)
                throw buoy::SceneError("builtin_scene: '" + name +
                                       "' is not one of: " + buoy::builtin_scene_names());
            return *json;
        },
        py::arg("name"),
        "The JSON text of a scene compiled into the library ('seed20k': the design's "
        "20,000-particle dam break), for parse_scene or json.loads.");
    m.def("simd_paths", &buoy::simd_paths,
          "The values World's simd accepts here: 'scalar', 'auto', then this CPU's targets.");

    py::class_<buoy::BodyView>(m, "Body", "A rigid body of the scene, as of when it was read.")
        .def_readonly("name", &buoy::BodyView::name)
        .def_property_readonly(
            "position", [](const buoy::BodyView& b) { return vec3(b.position); },
            "Centre of mass (x, y, z) [m].")
        .def_property_readonly(
            "orientation",
            [](const buoy::BodyView& b) {
                return py::make_tuple(b.orientation.w, b.orientation.x, b.orientation.y,
                                      b.orientation.z);
            },
            "Unit quaternion (w, x, y, z), body to world.")
        .def_property_readonly(
            "velocity", [](const buoy::BodyView& b) { return vec3(b.velocity); }, "[m/s]")
        .def_property_readonly(
            "angular_velocity", [](const buoy::BodyView& b) { return vec3(b.angular_velocity); },
            "[rad/s]")
        .def_property_readonly(
            "force", [](const buoy::BodyView& b) { return dvec3(b.fluid_force); },
            "The fluid's force on it in the last step [N].")
        .def_property_readonly(
            "torque", [](const buoy::BodyView& b) { return dvec3(b.fluid_torque); },
            "The fluid's torque about its centre in the last step [N m].")
        .def_readonly("mass", &buoy::BodyView::mass, "[kg]")
        .def_readonly("draft", &buoy::BodyView::draft,
                      "The free surface beside it minus its lowest point [m].")
        .def_readonly("archimedes_draft", &buoy::BodyView::archimedes_draft,
                      "Where Archimedes puts a floating body's lowest point below the surface "
                      "[m] (a sphere, or an upright box, lighter than the fluid), else None.")
        .def("__repr__", [](const buoy::BodyView& b) {
            return "<buoy.Body " + b.name + " at (" + std::to_string(b.position.x) + ", " +
                   std::to_string(b.position.y) + ", " + std::to_string(b.position.z) + ")>";
        });

    py::class_<ViewKeeper>(m, "_ViewKeeper", "Keeps a World alive behind a numpy view.");

    py::class_<PyWorld> world(
        m, "World",
        "The simulation of one scene.\n\n"
        "World(scene, threads=0, simd='auto', memory_budget=None)\n\n"
        "scene          a Scene (load_scene, parse_scene), a dict of the scene format's keys,\n"
        "               or a path\n"
        "threads        OpenMP threads for this world (0: the default, all cores)\n"
        "simd           'scalar', 'auto' or a target from simd_paths(), for this world alone\n"
        "memory_budget  bytes the world may hold (None: the machine's memory)\n\n"
        "The particle arrays x, y, z, vx, vy, vz, density, pressure and ids are read-only\n"
        "numpy views of the world's own memory, one array per component, in the world's\n"
        "order: each step re-sorts the particles by grid cell, and ids follows a particle.\n"
        "While a view is alive the world keeps its arrays in place, so a view taken before a\n"
        "step shows the state after it (its first len(view) particles). Positions and\n"
        "velocities are the last step's; density and pressure were computed at its start\n"
        "(refresh() recomputes them). positions and velocities are (N, 3) copies.\n\n"
        "Stepping releases the GIL; Ctrl-C stops a long advance after the current step.\n"
        "Bad input raises SceneError (a ValueError) naming the key and the value.");
    world
        .def(py::init([](const py::object& scene, int threads, const std::string& simd,
                         std::optional<double> memory_budget) {
                 buoy::WorldOptions options;
                 options.threads = threads;
                 options.simd = simd;
                 options.memory_budget_bytes = memory_budget;
                 const buoy::WorldDef def = scene_from(scene);
                 py::gil_scoped_release release;  // building a large world takes a while
                 return new PyWorld(def, options);
             }),
             py::arg("scene"), py::kw_only(), py::arg("threads") = 0, py::arg("simd") = "auto",
             py::arg("memory_budget") = py::none())
        .def(
            "step",
            [](PyWorld& w) {
                w.before_steps();
                py::gil_scoped_release release;
                w.world.step();
            },
            "One time step (the GIL released). Raises SimulationError when the run diverges.")
        .def(
            "advance_to",
            [](PyWorld& w, double t, bool progress, const py::object& callback) {
                return advance(w, t, progress, callback);
            },
            py::arg("t"), py::kw_only(), py::arg("progress") = false,
            py::arg("callback") = py::none(),
            "Steps until time t [s], the last step cut to end on it, with the GIL released. "
            "progress=True draws a bar on stderr (plain lines when it is not a terminal). "
            "callback(world), when given, runs after each step; a false result stops the run. "
            "Ctrl-C stops after the current step and raises KeyboardInterrupt; the world "
            "stays valid. Returns whether t was reached.")
        .def(
            "advance",
            [](PyWorld& w, double seconds, bool progress, const py::object& callback) {
                return advance(w, w.world.time() + seconds, progress, callback);
            },
            py::arg("seconds"), py::kw_only(), py::arg("progress") = false,
            py::arg("callback") = py::none(), "advance_to(time + seconds).")
        .def(
            "refresh",
            [](PyWorld& w) {
                w.before_steps();
                py::gil_scoped_release release;
                w.world.refresh();
            },
            "Re-sorts the particles and recomputes density and pressure for their present "
            "positions (the next step reuses the work).")
        .def_property_readonly(
            "time", [](const PyWorld& w) { return w.world.time(); }, "Simulated time [s].")
        .def_property_readonly(
            "last_time_step", [](const PyWorld& w) { return w.world.last_time_step(); },
            "The last step's length [s].")
        .def_property_readonly(
            "scene", [](const PyWorld& w) { return w.world.scene(); },
            "The Scene this world was built from.")
        .def_property_readonly(
            "threads", [](const PyWorld& w) { return w.world.options().threads; },
            "The thread count it was built with (0: the default).")
        .def_property_readonly(
            "simd", [](const PyWorld& w) { return w.world.simd(); },
            "The SIMD path it runs: 'scalar' or a target's name.")
        .def(
            "__len__", [](const PyWorld& w) { return w.world.size(); },
            "The number of fluid particles.")
        .def_property_readonly(
            "x", [](py::object self) { return read_only_view(self, &buoy::World::x); },
            "Positions' x [m]: a read-only view (float32), no copy.")
        .def_property_readonly(
            "y", [](py::object self) { return read_only_view(self, &buoy::World::y); },
            "Positions' y (up) [m]: a read-only view (float32), no copy.")
        .def_property_readonly(
            "z", [](py::object self) { return read_only_view(self, &buoy::World::z); },
            "Positions' z [m]: a read-only view (float32), no copy.")
        .def_property_readonly(
            "vx", [](py::object self) { return read_only_view(self, &buoy::World::vx); },
            "Velocities' x [m/s]: a read-only view (float32), no copy.")
        .def_property_readonly(
            "vy", [](py::object self) { return read_only_view(self, &buoy::World::vy); },
            "Velocities' y [m/s]: a read-only view (float32), no copy.")
        .def_property_readonly(
            "vz", [](py::object self) { return read_only_view(self, &buoy::World::vz); },
            "Velocities' z [m/s]: a read-only view (float32), no copy.")
        .def_property_readonly(
            "density", [](py::object self) { return read_only_view(self, &buoy::World::density); },
            "Densities [kg/m^3] as of the last step's start: a read-only view, no copy.")
        .def_property_readonly(
            "pressure",
            [](py::object self) { return read_only_view(self, &buoy::World::pressure); },
            "Pressures [Pa] as of the last step's start: a read-only view, no copy.")
        .def_property_readonly(
            "ids", [](py::object self) { return read_only_view(self, &buoy::World::ids); },
            "Each particle's own number (uint32): a read-only view, no copy.")
        .def_property_readonly(
            "positions",
            [](const PyWorld& w) { return stacked(w.world.x(), w.world.y(), w.world.z()); },
            "An (N, 3) float32 array of the positions: a copy (the world stores one array "
            "per component).")
        .def_property_readonly(
            "velocities",
            [](const PyWorld& w) { return stacked(w.world.vx(), w.world.vy(), w.world.vz()); },
            "An (N, 3) float32 array of the velocities: a copy.")
        .def_property_readonly(
            "particle_mass", [](const PyWorld& w) { return w.world.particle_mass(); },
            "Every particle's mass [kg].")
        .def_property_readonly(
            "live_views", [](const PyWorld& w) { return w.live_views; },
            "How many numpy views of the arrays are alive (they keep the arrays in place).")
        .def_property_readonly(
            "bodies",
            [](PyWorld& w) {
                py::gil_scoped_release release;
                return w.world.bodies();
            },
            "The bodies now, in the scene's order (measuring the drafts refreshes the world).")
        .def(
            "probes",
            [](PyWorld& w) {
                py::dict d;
                for (const buoy::ProbeValue& p : w.world.probes()) d[py::str(p.name)] = p.value;
                return d;
            },
            "The scene's probes now: {name: value} (heights [m], pressures [Pa]).")
        .def_property_readonly(
            "stats", [](const PyWorld& w) { return stats_dict(w.world.stats()); },
            "What the run has done so far, as a dict.")
        .def(
            "set_viscosity", [](PyWorld& w, float mu) { w.world.set_viscosity(mu); }, py::arg("mu"),
            "The dynamic viscosity from the next step on [Pa s].")
        .def(
            "set_surface_tension",
            [](PyWorld& w, float sigma, std::optional<std::string> model) {
                if (model) w.world.set_surface_tension_model(surface_tension_model(*model));
                w.world.set_surface_tension(sigma);
            },
            py::arg("sigma"), py::arg("model") = py::none(),
            "The surface tension from the next step on: sigma [N/m], or gamma for "
            "\"akinci2013\"; with model (\"csf\", \"akinci2013\" or \"muller2003\") also "
            "the force's model.")
        .def(
            "set_adhesion", [](PyWorld& w, float beta) { w.world.set_adhesion(beta); },
            py::arg("beta"),
            "Akinci's adhesion beta of the walls, and of the bodies that set none, from the "
            "next step on (akinci2013 only).")
        .def(
            "set_max_time_step", [](PyWorld& w, float dt) { w.world.set_max_time_step(dt); },
            py::arg("dt"), "The largest time step from the next step on [s].")
        .def(
            "pour",
            [](PyWorld& w, long particles) {
                w.refuse_if_viewed("pour");
                w.world.pour(particles);
            },
            py::arg("particles"),
            "Pours that many more particles from the scene's first nozzle (or, when it has "
            "none, one above the tank's centre). Raises BufferError while array views "
            "are alive.")
        .def(
            "drop_body",
            [](PyWorld& w, size_t index, std::array<float, 3> p) {
                w.world.drop_body(index, {p[0], p[1], p[2]});
            },
            py::arg("index"), py::arg("position"),
            "Puts body `index` at `position` (x, y, z), at rest, its orientation kept.")
        .def(
            "push_fluid",
            [](PyWorld& w, std::array<float, 3> c, float radius, std::array<float, 3> dv) {
                if (!(radius > 0.0f)) throw buoy::SceneError("push_fluid: radius must be > 0");
                w.world.push_fluid({c[0], c[1], c[2]}, radius, {dv[0], dv[1], dv[2]});
            },
            py::arg("centre"), py::arg("radius"), py::arg("velocity_change"),
            "Adds velocity_change, weighted by (1 - r/radius)^2, to the fluid within radius of "
            "centre.")
        .def(
            "shake_tank",
            [](PyWorld& w, std::array<double, 3> axis, double amplitude, double frequency,
               std::optional<double> cycles) {
                buoy::TankMotionDef m;
                m.axis = {axis[0], axis[1], axis[2]};
                const double length = glm::length(m.axis);
                if (!(length > 0.0)) throw buoy::SceneError("shake_tank: axis must not be zero");
                m.axis /= length;
                m.amplitude = amplitude;
                m.frequency = frequency;
                m.start = w.world.time();
                m.cycles = cycles;
                w.world.shake_tank(m);
            },
            py::arg("axis"), py::arg("amplitude"), py::arg("frequency"),
            py::arg("cycles") = py::none(),
            "Shakes the tank from now on: displacement amplitude (1 - cos 2 pi f t) along "
            "axis, for `cycles` periods (for ever when None).")
        .def(
            "save_state", [](const PyWorld& w) { return py::bytes(w.world.save_state()); },
            "The state that carries from step to step, as bytes (restore_state continues it).")
        .def(
            "restore_state",
            [](PyWorld& w, const py::bytes& state) {
                w.refuse_if_viewed("restore_state");
                w.world.restore_state(std::string(state));
            },
            py::arg("state"),
            "Continues the run save_state saved, in a world of the same scene. Raises "
            "BufferError while array views are alive.")
        .def(
            "write_vtu",
            [](const PyWorld& w, const std::string& path) {
                buoy::write_particles_vtu(w.world, path);
            },
            py::arg("path"), "Writes the particles as one VTK XML frame (.vtu) ParaView opens.")
        .def(
            "write_bodies_vtu",
            [](const PyWorld& w, const std::string& path) {
                buoy::write_bodies_vtu(w.world, path);
            },
            py::arg("path"), "Writes the bodies' surfaces (.vtu).")
        .def(
            "write_container_vtu",
            [](const PyWorld& w, const std::string& path) {
                buoy::write_container_vtu(w.world, path);
            },
            py::arg("path"), "Writes the tank's walls and the obstacles (.vtu).")
        .def(
            "write_checkpoint",
            [](PyWorld& w, const std::string& path) { buoy::write_checkpoint(w.world, path); },
            py::arg("path"), "Writes the state to a checkpoint file (as buoy run's).")
        .def(
            "read_checkpoint",
            [](PyWorld& w, const std::string& path) {
                w.refuse_if_viewed("read_checkpoint");
                buoy::read_checkpoint(w.world, path);
            },
            py::arg("path"), "Continues from a checkpoint file of the same scene.")
        .def("__repr__", [](const PyWorld& w) {
            return "<buoy.World " + w.world.scene().source + ": " + std::to_string(w.world.size()) +
                   " particles, t = " + std::to_string(w.world.time()) + " s, " + w.world.simd() +
                   ">";
        });

    py::class_<buoy::FrameSeries>(m, "FrameSeries",
                                  "A series of VTK frames ParaView opens as one: "
                                  "folder/stem_NNNNN.vtu and folder/stem.pvd.")
        .def(py::init([](const std::string& folder, const std::string& stem, bool bodies) {
                 return new buoy::FrameSeries(folder, stem,
                                              bodies ? buoy::FrameSeries::Content::Bodies
                                                     : buoy::FrameSeries::Content::Particles);
             }),
             py::arg("folder"), py::arg("stem") = "particles", py::arg("bodies") = false)
        .def(
            "write", [](buoy::FrameSeries& s, const PyWorld& w) { s.write(w.world); },
            py::arg("world"), "Adds a frame of the world now, at world.time.")
        .def_property_readonly("frames", &buoy::FrameSeries::frames);

    py::class_<buoy::ProbeTable>(m, "ProbeTable",
                                 "probes.csv: time, then a column per probe; a row per write.")
        .def(py::init([](const std::string& path, const PyWorld& w) {
                 return new buoy::ProbeTable(path, w.world);
             }),
             py::arg("path"), py::arg("world"))
        .def(
            "write", [](buoy::ProbeTable& t, PyWorld& w) { t.write(w.world); }, py::arg("world"));

    py::class_<buoy::BodyTable>(m, "BodyTable",
                                "bodies.csv: time, name, x, y, z, qw, qx, qy, qz, vx, vy, vz, wx, "
                                "wy, wz; a row per body per write.")
        .def(py::init<const std::string&>(), py::arg("path"))
        .def(
            "write", [](buoy::BodyTable& t, const PyWorld& w) { t.write(w.world); },
            py::arg("world"));
}
