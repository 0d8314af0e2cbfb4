#include "scene/scene_loader.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <set>

#include <glm/geometric.hpp>

#include "base/human_bytes.hpp"
#include "base/read_file.hpp"
#include "scene/json_reader.hpp"

namespace buoy {
namespace {

// "%g" of a number, for messages.
std::string shown_number(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
}

void positive(const JsonReader& r, std::string_view key, double v) {
    if (!(v > 0.0)) r.fail(key, "must be > 0");
}
void non_negative(const JsonReader& r, std::string_view key, double v) {
    if (!(v >= 0.0)) r.fail(key, "must be >= 0");
}

Aabb read_box(const JsonReader& parent, std::string_view key) {
    const JsonReader r = parent.child(key);
    r.expect_object({"min", "max"});
    Aabb b{r.required_vec3("min"), r.required_vec3("max")};
    for (int a = 0; a < 3; ++a)
        if (!(b.min[a] < b.max[a])) r.fail("max", "must be greater than min on every axis");
    return b;
}

bool inside(const Aabb& inner, const Aabb& outer, float tolerance) {
    for (int a = 0; a < 3; ++a)
        if (inner.min[a] < outer.min[a] - tolerance || inner.max[a] > outer.max[a] + tolerance)
            return false;
    return true;
}

// solver.density and solver.density_diffusion: a number (delta) or {"model", "delta"}.
// Diffusion asks for the continuity density, which is then the default; so does CSF, except
// where impulse coupling moves bodies (it shares the bodies' density into the summed density).
void read_density(const JsonReader& r, SolverDef& s, bool impulse_bodies) {
    DensityDiffusionDef& diffusion = s.density_diffusion;
    if (r.has("density_diffusion")) {
        if (r.child("density_diffusion").value().is_object()) {
            const JsonReader d = r.child("density_diffusion");
            d.expect_object({"model", "delta"});
            const std::string model = d.string("model", "fourtakas2019");
            if (model == "fourtakas2019")
                diffusion.model = DensityDiffusionModel::Fourtakas2019;
            else if (model == "molteni2009")
                diffusion.model = DensityDiffusionModel::Molteni2009;
            else
                d.fail("model", "must be \"fourtakas2019\" or \"molteni2009\"");
            diffusion.delta = float(d.number("delta", kDefaultDiffusionDelta));
            if (!(diffusion.delta >= 0.0f && diffusion.delta <= 1.0f))
                d.fail("delta", "must be between 0 and 1");
        } else {
            diffusion.delta = float(r.required_number("density_diffusion"));
            if (!(diffusion.delta >= 0.0f && diffusion.delta <= 1.0f))
                r.fail("density_diffusion", "must be between 0 and 1 (delta), or an object");
        }
    }
    // CSF's Laplace jump is right with the continuity density; the summed density's deficit
    // at the free surface lowers the outer particles' pressure, and the drop's reads high
    // (docs/validation.md, "Surface tension", has the figures).
    const bool csf =
        s.surface_tension > 0.0f && s.surface_tension_model == SurfaceTensionModel::Csf;
    const bool continuity_default = diffusion.on() || (csf && !s.is_dfsph() && !impulse_bodies);
    const std::string density =
        r.string("density", continuity_default ? "continuity" : "summation");
    if (density == "summation")
        s.density = DensityMethod::Summation;
    else if (density == "continuity")
        s.density = DensityMethod::Continuity;
    else
        r.fail("density", "must be \"summation\" or \"continuity\"");
    if (s.is_dfsph() && (s.carries_density() || diffusion.on()))
        r.fail(r.has("density") ? "density" : "density_diffusion",
               "the continuity density and its diffusion are WCSPH's; DFSPH sums density");
    if (diffusion.on() && !s.carries_density())
        r.fail("density_diffusion",
               "diffuses the continuity density: set solver.density to \"continuity\" (or "
               "leave it out)");
    // The switch reads the flow's compression from the density pass's rate, which with the
    // continuity density carries the diffusive term as well; DFSPH's viscosity pass has no
    // per-particle alpha yet.
    if (s.viscosity_switch && (s.is_dfsph() || s.carries_density()))
        r.fail("artificial_viscosity",
               s.is_dfsph() ? "model \"morris_monaghan1997\" is WCSPH's (not yet DFSPH's)"
                            : "model \"morris_monaghan1997\" works with solver.density "
                              "\"summation\" (not yet \"continuity\")");
    if (s.carries_density() && impulse_bodies)
        r.fail(r.has("density") ? "density" : "density_diffusion",
               "\"continuity\" works with coupling.method \"pressure\": impulse coupling "
               "shares the bodies' density into the summed density");
}

// solver.surface_tension: a number (Müller's sigma, as before the models), or {"model",
// "sigma", ...}; solver.surface_threshold beside the number, inside the object for Müller's.
void read_surface_tension(const JsonReader& r, SolverDef& s) {
    if (r.has("surface_tension") && r.child("surface_tension").value().is_object()) {
        const JsonReader t = r.child("surface_tension");
        t.expect_object({"model", "sigma", "surface_threshold", "gamma", "adhesion"});
        if (r.has("surface_threshold"))
            r.fail("surface_threshold",
                   "goes inside the surface_tension object when that is an object");
        const std::optional<SurfaceTensionModel> model =
            surface_tension_model_named(t.string("model", "csf"));
        if (!model) t.fail("model", "must be \"csf\", \"akinci2013\" or \"muller2003\"");
        s.surface_tension_model = *model;
        const bool akinci = s.surface_tension_model == SurfaceTensionModel::Akinci2013;
        for (const char* key : {"gamma", "adhesion"})
            if (t.has(key) && !akinci) t.fail(key, "is Akinci's (model \"akinci2013\") only");
        if (akinci) {
            if (t.has("sigma"))
                t.fail("sigma", "akinci2013 takes \"gamma\", its own coefficient, not yet sigma");
            s.surface_tension = float(t.number("gamma", 0.0));
            non_negative(t, "gamma", s.surface_tension);
            s.adhesion = float(t.number("adhesion", 0.0));
            non_negative(t, "adhesion", s.adhesion);
            return;
        }
        s.surface_tension = float(t.required_number("sigma"));
        non_negative(t, "sigma", s.surface_tension);
        if (t.has("surface_threshold") && *model != SurfaceTensionModel::Muller2003)
            t.fail("surface_threshold", "is Müller's (model \"muller2003\") only");
        s.surface_threshold = float(t.number("surface_threshold", s.surface_threshold));
        non_negative(t, "surface_threshold", s.surface_threshold);
        return;
    }
    s.surface_tension = float(r.number("surface_tension", s.surface_tension));
    non_negative(r, "surface_tension", s.surface_tension);
    s.surface_threshold = float(r.number("surface_threshold", s.surface_threshold));
    non_negative(r, "surface_threshold", s.surface_threshold);
}

// solver.artificial_viscosity: a number (a constant alpha), or {"model": "constant", "alpha"}
// or {"model": "morris_monaghan1997", "alpha_min", "alpha_max", "decay"}.
void read_artificial_viscosity(const JsonReader& r, SolverDef& s) {
    // A constant alpha, read under `key` of `j`.
    auto constant_alpha = [](const JsonReader& j, const char* key, double alpha) {
        if (!(alpha >= 0.0 && alpha <= 1.0)) j.fail(key, "must be between 0 and 1");
        return float(alpha);
    };
    if (!(r.has("artificial_viscosity") && r.child("artificial_viscosity").value().is_object())) {
        s.artificial_viscosity = constant_alpha(
            r, "artificial_viscosity", r.number("artificial_viscosity", s.artificial_viscosity));
        return;
    }
    const JsonReader a = r.child("artificial_viscosity");
    a.expect_object({"model", "alpha", "alpha_min", "alpha_max", "decay"});
    const std::string model = a.string("model", "morris_monaghan1997");
    if (model == "constant") {
        for (const char* key : {"alpha_min", "alpha_max", "decay"})
            if (a.has(key)) a.fail(key, "is the switch's (model \"morris_monaghan1997\") only");
        s.artificial_viscosity = constant_alpha(a, "alpha", a.required_number("alpha"));
        return;
    }
    if (model != "morris_monaghan1997")
        a.fail("model", "must be \"morris_monaghan1997\" or \"constant\"");
    if (a.has("alpha"))
        a.fail("alpha", "is the constant model's; the switch takes alpha_min and alpha_max");
    ViscositySwitchDef v;
    v.alpha_max = float(a.number("alpha_max", v.alpha_max));
    if (!(v.alpha_max >= 0.0f && v.alpha_max <= 1.0f))
        a.fail("alpha_max", "must be between 0 and 1");
    v.alpha_min = float(a.number("alpha_min", v.alpha_min));
    if (!(v.alpha_min >= 0.0f && v.alpha_min <= v.alpha_max))
        a.fail("alpha_min", "must be between 0 and alpha_max");
    v.decay = float(a.number("decay", v.decay));
    if (!(v.decay >= 0.01f && v.decay <= 10.0f)) a.fail("decay", "must be between 0.01 and 10");
    s.viscosity_switch = v;
}

SolverDef read_solver(const JsonReader& r) {
    r.expect_object({"method", "particle_spacing", "support_factor", "rest_density", "gravity",
                     "kernel", "viscosity", "artificial_viscosity", "surface_tension",
                     "surface_threshold", "speed_of_sound", "equation_of_state", "time_step",
                     "density", "density_diffusion", "dfsph"});
    SolverDef s;
    s.method = r.string("method", s.method);
    if (s.method != "wcsph" && s.method != "dfsph")
        r.fail("method", "must be \"wcsph\" or \"dfsph\"");
    if (r.has("dfsph")) {
        const JsonReader d = r.child("dfsph");
        d.expect_object({"density_error", "divergence_error", "min_iterations", "max_iterations",
                         "warm_start", "boundary"});
        DfsphDef& f = s.dfsph;
        f.density_tolerance = float(d.number("density_error", f.density_tolerance));
        if (!(f.density_tolerance > 0.0f && f.density_tolerance < 0.1f))
            d.fail("density_error", "must be in (0, 0.1)");
        f.divergence_tolerance = float(d.number("divergence_error", f.divergence_tolerance));
        if (!(f.divergence_tolerance > 0.0f && f.divergence_tolerance < 0.1f))
            d.fail("divergence_error", "must be in (0, 0.1)");
        f.max_iterations = int(d.number("max_iterations", f.max_iterations));
        if (!(f.max_iterations >= 1 && f.max_iterations <= 10000))
            d.fail("max_iterations", "must be between 1 and 10000");
        f.min_iterations = int(d.number("min_iterations", f.min_iterations));
        if (!(f.min_iterations >= 0 && f.min_iterations <= f.max_iterations))
            d.fail("min_iterations", "must be between 0 and max_iterations");
        f.warm_start = d.boolean("warm_start", f.warm_start);
        const std::string boundary = d.string("boundary", "pressure");
        if (boundary != "pressure" && boundary != "mirror")
            d.fail("boundary", "must be \"pressure\" or \"mirror\"");
        f.pressure_walls = boundary == "pressure";
    }
    s.particle_spacing = float(r.number("particle_spacing", s.particle_spacing));
    positive(r, "particle_spacing", s.particle_spacing);
    // Above this the kernels' constants (1/h^9) and the support radius leave float's range
    // (a spacing of 3.4e38 m gave an infinite support radius).
    if (!(s.particle_spacing <= 1000.0f)) r.fail("particle_spacing", "must be at most 1000 m");
    s.support_factor = float(r.number("support_factor", s.support_factor));
    if (!(s.support_factor >= 1.5f && s.support_factor <= 4.0f))
        r.fail("support_factor", "must be between 1.5 and 4");
    const std::string kernel = r.string("kernel", "cubic");
    if (kernel == "cubic")
        s.kernel = KernelPair::Cubic;
    else if (kernel == "spiky")
        s.kernel = KernelPair::Spiky;
    else if (kernel == "poly6-spiky")
        s.kernel = KernelPair::Poly6Spiky;
    else
        r.fail("kernel", "must be \"cubic\", \"spiky\" or \"poly6-spiky\"");
    s.rest_density = float(r.number("rest_density", s.rest_density));
    positive(r, "rest_density", s.rest_density);
    s.gravity = r.vec3("gravity", s.gravity);
    s.viscosity = float(r.number("viscosity", s.viscosity));
    non_negative(r, "viscosity", s.viscosity);
    read_artificial_viscosity(r, s);
    read_surface_tension(r, s);
    if (r.has("speed_of_sound")) {
        s.speed_of_sound = float(r.required_number("speed_of_sound"));
        positive(r, "speed_of_sound", *s.speed_of_sound);
    }
    if (r.has("equation_of_state")) {
        const JsonReader e = r.child("equation_of_state");
        e.expect_object({"type", "gamma", "stiffness"});
        const std::string type = e.string("type", "tait");
        if (type == "tait")
            s.eos = EquationOfState::Tait;
        else if (type == "linear")
            s.eos = EquationOfState::Linear;
        else
            e.fail("type", "must be \"tait\" or \"linear\"");
        s.tait_gamma = float(e.number("gamma", s.tait_gamma));
        if (!(s.tait_gamma >= 1.0f)) e.fail("gamma", "must be >= 1");
        if (e.has("stiffness")) {
            s.stiffness = float(e.required_number("stiffness"));
            positive(e, "stiffness", *s.stiffness);
        }
    }
    if (r.has("time_step")) {
        const JsonReader t = r.child("time_step");
        t.expect_object({"mode", "cfl", "max", "fixed"});
        const std::string mode = t.string("mode", "cfl");
        if (mode == "cfl")
            s.time_step_mode = TimeStepMode::Cfl;
        else if (mode == "fixed")
            s.time_step_mode = TimeStepMode::Fixed;
        else
            t.fail("mode", "must be \"cfl\" or \"fixed\"");
        s.cfl = float(t.number("cfl", s.cfl));
        if (!(s.cfl > 0.0f && s.cfl <= 1.0f)) t.fail("cfl", "must be in (0, 1]");
        s.time_step_max = float(t.number("max", s.time_step_max));
        positive(t, "max", s.time_step_max);
        s.time_step_fixed = float(t.number("fixed", std::min(s.time_step_fixed, s.time_step_max)));
        positive(t, "fixed", s.time_step_fixed);
    }
    return s;
}

// Beyond about 1000 g a shaken tank is more likely a typo than a test rig.
constexpr double kMaxTankAcceleration = 1e4;  // [m/s^2]

// A frame every 0.1 ms at the most: the run loop ends a frame within 1e-9 s of its time, and
// frames far shorter than a step would be written with no step between them.
constexpr double kMaxFramesPerSecond = 1e4;
constexpr double kMaxProbeRowsPerSecond = 1e5;

TankMotionDef read_tank_motion(const JsonReader& r) {
    r.expect_object({"axis", "amplitude", "frequency", "start", "cycles"});
    TankMotionDef m;
    const glm::dvec3 axis(r.vec3("axis", glm::vec3(m.axis)));
    const double len = glm::length(axis);  // in double: squares of large floats overflow
    if (!(len > 1e-6)) r.fail("axis", "must not be the zero vector");
    m.axis = axis / len;
    m.amplitude = r.required_number("amplitude");
    non_negative(r, "amplitude", m.amplitude);
    if (!(m.amplitude <= 1000.0)) r.fail("amplitude", "must be at most 1000 m");
    m.frequency = r.required_number("frequency");
    positive(r, "frequency", m.frequency);
    const double peak = m.peak_acceleration();
    if (!(peak <= kMaxTankAcceleration))
        r.fail("frequency", "with amplitude " + shown_number(m.amplitude) +
                                " m gives a peak acceleration of " + shown_number(peak) +
                                " m/s^2; at most 1e4 m/s^2 (about 1000 g)");
    m.start = r.number("start", m.start);
    non_negative(r, "start", m.start);
    if (r.has("cycles")) {
        const double cycles = r.required_number("cycles");
        // Whole or half periods end with the tank at rest: otherwise it would stop dead.
        if (!(cycles > 0.0 && cycles <= 1e9 && std::round(2.0 * cycles) == 2.0 * cycles))
            r.fail("cycles", "must be a positive multiple of 0.5 (the tank ends at rest)");
        m.cycles = cycles;
    }
    return m;
}

ContainerDef read_container(const JsonReader& r) {
    r.expect_object({"min", "max", "open_top", "slip", "motion"});
    ContainerDef c;
    c.box = {r.required_vec3("min"), r.required_vec3("max")};
    for (int a = 0; a < 3; ++a)
        if (!(c.box.min[a] < c.box.max[a])) r.fail("max", "must be greater than min on every axis");
    c.open_top = r.boolean("open_top", c.open_top);
    const std::string slip = r.string("slip", "free");
    if (slip == "free")
        c.slip = Slip::Free;
    else if (slip == "no-slip" || slip == "no_slip")
        c.slip = Slip::NoSlip;
    else
        r.fail("slip", "must be \"free\" or \"no-slip\"");
    if (r.has("motion")) c.motion = read_tank_motion(r.child("motion"));
    return c;
}

// Every corner of the body (its bounding box for a sphere) within the container, or the
// space above an open top.
bool body_inside(const BodyDef& b, const ContainerDef& c) {
    Aabb reach = c.box;
    if (c.open_top) reach.max.y += c.box.extent().y;
    const float eps = 1e-6f;
    const Aabb grown{reach.min - eps, reach.max + eps};
    if (b.shape == BodyShape::Sphere)
        return grown.contains(b.position - b.radius) && grown.contains(b.position + b.radius);
    if (b.shape == BodyShape::Mesh) {
        for (const glm::vec3& v : b.mesh->vertices)
            if (!grown.contains(b.position + b.orientation * v)) return false;
        return true;
    }
    for (int corner = 0; corner < 8; ++corner) {
        const glm::vec3 local(corner & 1 ? 0.5f : -0.5f, corner & 2 ? 0.5f : -0.5f,
                              corner & 4 ? 0.5f : -0.5f);
        if (!grown.contains(b.position + b.orientation * (local * b.size))) return false;
    }
    return true;
}

// The body's thinnest extent: its diameter, its shortest edge, or a mesh's thinnest side of
// its bounding box in its own frame.
float thinnest_extent(const BodyDef& b) {
    if (b.shape == BodyShape::Sphere) return 2.0f * b.radius;
    if (b.shape == BodyShape::Box) return std::min({b.size.x, b.size.y, b.size.z});
    glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
    for (const glm::vec3& v : b.mesh->vertices) lo = glm::min(lo, v), hi = glm::max(hi, v);
    const glm::vec3 e = hi - lo;
    return std::min({e.x, e.y, e.z});
}

// A mesh body's sampling tests every lattice point of its bounding box against every
// triangle (body_sampling.cpp): bounded, so that a large OBJ cannot make the world's build
// run for hours.
void check_mesh_work(const JsonReader& r, const std::string& where, const MeshShape& mesh,
                     float spacing) {
    const size_t triangles = mesh.triangles.size() / 3;
    if (triangles > kMaxMeshTriangles)
        r.fail("mesh", where + "the OBJ file has " + std::to_string(triangles) +
                           " triangles, more than the " + std::to_string(kMaxMeshTriangles) +
                           " a body may have");
    const glm::dvec3 lattice = mesh.sampling_lattice(spacing);
    const double points = lattice.x * lattice.y * lattice.z;
    const double tests = points * double(triangles);
    if (tests > kMaxMeshSampleTests) {
        char what[320];
        std::snprintf(what, sizeof what,
                      "%zu triangles over %.3g lattice points at solver.particle_spacing %g make "
                      "%.3g point-triangle tests, more than the %.0e its sampling may take: use "
                      "a coarser mesh or a larger spacing",
                      triangles, points, double(spacing), tests, kMaxMeshSampleTests);
        r.fail("mesh", where + what);
    }
}

std::vector<BodyDef> read_bodies(const JsonReader& list, const ContainerDef& container,
                                 const SolverDef& solver, const std::string& file) {
    const float spacing = solver.particle_spacing;
    std::vector<BodyDef> bodies;
    std::set<std::string> names;
    for (size_t i = 0; i < list.array_size(); ++i) {
        const JsonReader r = list.element(i);
        r.expect_object({"name", "shape", "radius", "size", "mesh", "scale", "density", "mass",
                         "position", "orientation", "velocity", "angular_velocity", "dynamic",
                         "hold_until", "friction", "restitution", "adhesion"});
        BodyDef b;
        b.name = r.string("name", "body" + std::to_string(i));
        if (b.name.empty() || b.name.find_first_of(",\"\n\r") != std::string::npos)
            r.fail("name", "must be a non-empty name without commas or quotes");
        if (!names.insert(b.name).second) r.fail("name", "is used by another body");
        const std::string where = "body \"" + b.name + "\": ";
        const std::string shape = r.required_string("shape");
        if (shape == "sphere") {
            b.shape = BodyShape::Sphere;
            b.radius = float(r.required_number("radius"));
            if (!(b.radius > 0.0f)) r.fail("radius", where + "must be > 0");
            if (r.has("size")) r.fail("size", where + "a sphere takes \"radius\", not \"size\"");
        } else if (shape == "box") {
            b.shape = BodyShape::Box;
            b.size = r.required_vec3("size");
            if (!(b.size.x > 0.0f && b.size.y > 0.0f && b.size.z > 0.0f))
                r.fail("size", where + "every edge must be > 0");
            if (r.has("radius")) r.fail("radius", where + "a box takes \"size\", not \"radius\"");
        } else if (shape == "mesh") {
            b.shape = BodyShape::Mesh;
            b.mesh_file = r.required_string("mesh");
            const float scale = float(r.number("scale", 1.0));
            if (!(scale > 0.0f)) r.fail("scale", where + "must be > 0");
            // Relative to the scene file's folder.
            std::filesystem::path path(b.mesh_file);
            if (path.is_relative()) path = std::filesystem::path(file).parent_path() / path;
            std::string error;
            b.mesh = load_obj_mesh(path.string(), scale, error);
            if (!b.mesh) r.fail("mesh", where + error);
            check_mesh_work(r, where, *b.mesh, spacing);
        } else {
            r.fail("shape", where + "must be \"sphere\", \"box\" or \"mesh\"");
        }
        if (b.shape != BodyShape::Mesh && (r.has("mesh") || r.has("scale")))
            r.fail(r.has("mesh") ? "mesh" : "scale", where + "only a \"mesh\" body takes it");
        if (r.has("density") == r.has("mass"))
            r.fail("density", where + "give exactly one of \"density\" and \"mass\"");
        if (r.has("density")) {
            b.density = float(r.required_number("density"));
            if (!(b.density > 0.0f)) r.fail("density", where + "must be > 0");
        } else {
            const double mass = r.required_number("mass");
            if (!(mass > 0.0)) r.fail("mass", where + "must be > 0");
            b.density = float(mass / double(b.volume()));
        }
        b.position = r.required_vec3("position");
        if (r.has("orientation")) {
            const JsonReader o = r.child("orientation");
            if (o.array_size() != 4) o.fail_here(where + "must be a quaternion [w, x, y, z]");
            float q[4];
            for (size_t k = 0; k < 4; ++k) {
                const auto& v = o.value()[k];
                if (!JsonReader::is_finite_float(v))
                    o.fail_here(where + "must hold finite numbers");
                q[k] = v.get<float>();
            }
            // In double: the squares of large floats would overflow to infinity.
            const double len = std::sqrt(double(q[0]) * q[0] + double(q[1]) * q[1] +
                                         double(q[2]) * q[2] + double(q[3]) * q[3]);
            if (!(len > 1e-6)) o.fail_here(where + "must not be the zero quaternion");
            b.orientation = glm::quat(float(q[0] / len), float(q[1] / len), float(q[2] / len),
                                      float(q[3] / len));
        }
        b.velocity = r.vec3("velocity", b.velocity);
        b.angular_velocity = r.vec3("angular_velocity", b.angular_velocity);
        b.dynamic = r.boolean("dynamic", b.dynamic);
        b.hold_until = r.number("hold_until", b.hold_until);
        non_negative(r, "hold_until", b.hold_until);
        b.friction = float(r.number("friction", b.friction));
        non_negative(r, "friction", b.friction);
        b.restitution = float(r.number("restitution", b.restitution));
        if (!(b.restitution >= 0.0f && b.restitution <= 1.0f))
            r.fail("restitution", where + "must be between 0 and 1");
        if (r.has("adhesion")) {
            if (solver.surface_tension_model != SurfaceTensionModel::Akinci2013)
                r.fail("adhesion", where +
                                       "is Akinci's: set solver.surface_tension.model to "
                                       "\"akinci2013\"");
            b.adhesion = float(r.required_number("adhesion"));
            if (!(*b.adhesion >= 0.0f)) r.fail("adhesion", where + "must be >= 0");
        }
        // Boundary particles a spacing apart sample the body's surface: across less than two
        // spacings, the fluid sees a few particles, not the body (a 1 um ball of half water's
        // density sank, with one particle).
        if (const float thinnest = thinnest_extent(b); !(thinnest >= 2.0f * spacing)) {
            char what[160];
            std::snprintf(what, sizeof what,
                          "is %.3g m across at its thinnest, less than 2 particle spacings "
                          "(%.3g m): the fluid cannot resolve it",
                          double(thinnest), 2.0 * double(spacing));
            r.fail(b.shape == BodyShape::Sphere ? "radius"
                   : b.shape == BodyShape::Box  ? "size"
                   : r.has("scale")             ? "scale"
                                                : "mesh",
                   where + what);
        }
        if (!body_inside(b, container))
            r.fail("position", where + "the body lies (partly) outside the container");
        bodies.push_back(b);
    }
    return bodies;
}

}  // namespace

WorldDef parse_scene(const std::string& text, const std::string& file) {
    // The message's line:column for a byte offset into the text.
    auto position = [&](size_t byte) {
        size_t line = 1, col = 1;
        for (size_t i = 0; i < byte && i < text.size(); ++i) {
            if (text[i] == '\n')
                ++line, col = 1;
            else
                ++col;
        }
        return file + ":" + std::to_string(line) + ":" + std::to_string(col);
    };
    check_json_nesting(text, file, kMaxSceneNesting);
    nlohmann::json root;
    try {
        root = nlohmann::json::parse(text);
    } catch (const nlohmann::json::parse_error& e) {
        std::string what = e.what();
        const auto pos = what.find("parse error");
        if (pos != std::string::npos) what = what.substr(pos);
        throw SceneError(position(e.byte == 0 ? 0 : e.byte - 1) + ": malformed JSON: " + what);
    } catch (const nlohmann::json::exception& e) {
        // A number beyond double's range (1e400) is not a parse_error and carries no offset;
        // the message quotes the literal ("number overflow parsing '1e400'"), so find it.
        std::string what = e.what();
        const auto pos = what.find("] ");
        if (pos != std::string::npos) what = what.substr(pos + 2);
        size_t at = 0;
        const auto open = what.find('\''), close = what.rfind('\'');
        if (open != std::string::npos && close > open) {
            const size_t found = text.find(what.substr(open + 1, close - open - 1));
            if (found != std::string::npos) at = found;
        }
        throw SceneError(position(at) + ": malformed JSON: " + what);
    }
    const JsonReader top(root, file);
    top.expect_object({"name", "description", "duration", "solver", "container", "fluid",
                       "emitters", "obstacles", "probes", "bodies", "coupling", "output",
                       "parallel"});
    WorldDef w;
    w.source = file;
    w.duration = top.number("duration", w.duration);
    positive(top, "duration", w.duration);
    if (top.has("name")) (void)top.string("name", "");
    if (top.has("description")) (void)top.string("description", "");
    if (top.has("solver")) w.solver = read_solver(top.child("solver"));
    w.container = read_container(top.child("container"));
    const float s = w.solver.particle_spacing;
    const Aabb& tank = w.container.box;

    if (top.has("fluid")) {
        const JsonReader list = top.child("fluid");
        for (size_t i = 0; i < list.array_size(); ++i) {
            const JsonReader f = list.element(i);
            f.expect_object({"box", "sphere", "ellipsoid", "velocity"});
            const int shapes = int(f.has("box")) + int(f.has("sphere")) + int(f.has("ellipsoid"));
            if (shapes != 1)
                f.fail_here("give a fluid block one of \"box\", \"sphere\" or \"ellipsoid\"");
            FluidBlockDef block{f.has("box") ? read_box(f, "box") : Aabb{},
                                f.vec3("velocity", glm::vec3(0.0f))};
            const char* shape = f.has("box") ? "box" : f.has("sphere") ? "sphere" : "ellipsoid";
            if (!f.has("box")) {
                const JsonReader e = f.child(shape);
                const bool ball = f.has("sphere");
                e.expect_object({"centre", ball ? "radius" : "radii"});
                const glm::vec3 centre = e.required_vec3("centre");
                block.radii =
                    ball ? glm::vec3(float(e.required_number("radius"))) : e.required_vec3("radii");
                for (int a = 0; a < 3; ++a)
                    if (!(block.radii[a] >= 0.5f * s))
                        e.fail(ball ? "radius" : "radii",
                               "must be at least half the particle spacing (" +
                                   std::to_string(0.5f * s) + " m)");
                block.box = {centre - block.radii, centre + block.radii};
            }
            if (!inside(block.box, tank, 1e-6f))
                f.child(shape).fail_here("block lies (partly) outside the container");
            w.fluid.push_back(block);
        }
    }
    if (top.has("obstacles")) {
        const JsonReader list = top.child("obstacles");
        for (size_t i = 0; i < list.array_size(); ++i) {
            const JsonReader o = list.element(i);
            o.expect_object({"box"});
            ObstacleDef obstacle{read_box(o, "box")};
            if (!inside(obstacle.box, tank, 1e-6f))
                o.child("box").fail_here("obstacle lies (partly) outside the container");
            w.obstacles.push_back(obstacle);
        }
    }
    if (top.has("emitters")) {
        const JsonReader list = top.child("emitters");
        for (size_t i = 0; i < list.array_size(); ++i) {
            const JsonReader e = list.element(i);
            e.expect_object({"position", "direction", "radius", "speed", "max_particles", "rate",
                             "start", "stop"});
            EmitterDef em;
            em.position = e.required_vec3("position");
            em.direction = e.vec3("direction", em.direction);
            // In double: the squares of large floats would overflow to infinity.
            const double len = glm::length(glm::dvec3(em.direction));
            if (!(len > 1e-6)) e.fail("direction", "must not be the zero vector");
            em.direction = glm::vec3(glm::dvec3(em.direction) / len);
            em.radius = float(e.number("radius", em.radius));
            if (!(em.radius >= 0.5f * s))
                e.fail("radius", "must be at least half the particle spacing");
            // The nozzle's disc is sampled at the spacing: a radius of 1e38 m would never end.
            const glm::vec3 tank_size = tank.extent();
            const float largest = std::max({tank_size.x, tank_size.y, tank_size.z});
            if (!(em.radius <= largest))
                e.fail("radius", "must be at most the container's largest side (" +
                                     shown_number(largest) + " m)");
            em.speed = float(e.number("speed", em.speed));
            positive(e, "speed", em.speed);
            em.max_particles = e.integer("max_particles", em.max_particles);
            if (em.max_particles < 0) e.fail("max_particles", "must be >= 0");
            if (double(em.max_particles) > kMaxParticles)
                e.fail("max_particles", "is more than the 2e9 particles this build supports");
            em.start = e.number("start", em.start);
            non_negative(e, "start", em.start);
            if (e.has("rate")) {
                em.rate = e.required_number("rate");
                positive(e, "rate", em.rate);
            }
            em.stop = e.number("stop", em.stop);
            if (!(em.stop > em.start)) e.fail("stop", "must be later than start");
            Aabb reach = tank;
            reach.max.y = tank.max.y + (w.container.open_top ? tank.extent().y : 0.0f);
            if (!reach.contains(em.position))
                e.fail("position",
                       "must lie inside the container (or the space above an open top)");
            w.emitters.push_back(em);
        }
    }
    if (top.has("probes")) {
        const JsonReader list = top.child("probes");
        std::set<std::string> names;
        for (size_t i = 0; i < list.array_size(); ++i) {
            const JsonReader p = list.element(i);
            p.expect_object({"name", "type", "position", "mode", "diameter", "normal"});
            ProbeDef probe;
            probe.name = p.required_string("name");
            if (probe.name.empty() || probe.name == "time" ||
                probe.name.find_first_of(",\"\n\r") != std::string::npos)
                p.fail("name", "must be a non-empty name without commas or quotes, not \"time\"");
            if (!names.insert(probe.name).second) p.fail("name", "is used by another probe");
            const std::string type = p.required_string("type");
            const JsonReader pos = p.child("position");
            const size_t n = pos.array_size();
            auto coord = [&](size_t k) {
                const auto& v = pos.value()[k];
                if (!JsonReader::is_finite_float(v)) pos.fail_here("must hold finite numbers");
                return v.get<float>();
            };
            if (type == "height") {
                probe.type = ProbeType::Height;
                for (const char* key : {"diameter", "normal"})
                    if (p.has(key)) p.fail(key, "is for pressure probes only");
                if (n != 2) pos.fail_here("a height probe takes [x, z]");
                probe.position = {coord(0), tank.min.y, coord(1)};
                if (probe.position.x < tank.min.x || probe.position.x > tank.max.x ||
                    probe.position.z < tank.min.z || probe.position.z > tank.max.z)
                    pos.fail_here("must lie inside the container's x-z extent");
                if (p.has("mode")) {
                    const std::string mode = p.required_string("mode");
                    if (mode == "column")
                        probe.height_mode = HeightMode::Column;
                    else if (mode == "highest")
                        probe.height_mode = HeightMode::Highest;
                    else
                        p.fail("mode", "must be \"column\" or \"highest\"");
                }
            } else if (type == "pressure") {
                if (p.has("mode")) p.fail("mode", "is for height probes only");
                if (p.has("diameter") != p.has("normal"))
                    p.fail(p.has("diameter") ? "diameter" : "normal",
                           "a sensor's face takes both \"diameter\" and \"normal\"");
                if (p.has("diameter")) {
                    const double d = p.required_number("diameter");
                    const glm::vec3 extent = tank.extent();
                    if (!(d > 0.0) || d > double(std::max({extent.x, extent.y, extent.z})))
                        p.fail("diameter", "must be > 0 and at most the container's size [m]");
                    const glm::vec3 n = p.required_vec3("normal");
                    const float length = glm::length(n);
                    if (!(length > 1e-6f) || !std::isfinite(length))
                        p.fail("normal", "must be a non-zero direction");
                    probe.diameter = float(d);
                    probe.normal = n / length;
                }
                probe.type = ProbeType::Pressure;
                if (n != 3) pos.fail_here("a pressure probe takes [x, y, z]");
                probe.position = {coord(0), coord(1), coord(2)};
                if (!tank.contains(probe.position)) pos.fail_here("must lie inside the container");
            } else {
                p.fail("type", "must be \"height\" or \"pressure\"");
            }
            w.probes.push_back(probe);
        }
    }
    if (top.has("bodies")) w.bodies = read_bodies(top.child("bodies"), w.container, w.solver, file);
    if (top.has("coupling")) {
        const JsonReader c = top.child("coupling");
        c.expect_object({"method", "slip", "restitution"});
        const std::string method = c.string("method", "pressure");
        if (method == "pressure")
            w.coupling.method = CouplingMethod::Pressure;
        else if (method == "impulse")
            w.coupling.method = CouplingMethod::Impulse;
        else
            c.fail("method", "must be \"pressure\" or \"impulse\"");
        const std::string slip = c.string("slip", "no-slip");
        if (slip == "no-slip")
            w.coupling.slip = Slip::NoSlip;
        else if (slip == "free")
            w.coupling.slip = Slip::Free;
        else
            c.fail("slip", "must be \"no-slip\" or \"free\"");
        w.coupling.restitution = float(c.number("restitution", w.coupling.restitution));
        if (!(w.coupling.restitution >= 0.0f && w.coupling.restitution <= 1.0f))
            c.fail("restitution", "must be between 0 and 1");
    }
    if (top.has("output")) {
        const JsonReader o = top.child("output");
        o.expect_object({"fps", "probe_fps", "particles", "checkpoint", "loads"});
        w.output.fps = o.number("fps", w.output.fps);
        positive(o, "fps", w.output.fps);
        if (w.output.fps > kMaxFramesPerSecond)
            o.fail("fps", "must be at most 10000 frames per simulated second");
        if (o.has("probe_fps")) {
            w.output.probe_fps = o.required_number("probe_fps");
            positive(o, "probe_fps", w.output.probe_fps);
            if (w.output.probe_fps > kMaxProbeRowsPerSecond)
                o.fail("probe_fps", "must be at most 100000 rows per simulated second");
        }
        const std::string particles = o.string("particles", "vtk");
        if (particles == "vtk")
            w.output.particles = true;
        else if (particles == "none")
            w.output.particles = false;
        else
            o.fail("particles", "must be \"vtk\" or \"none\"");
        w.output.checkpoint = o.boolean("checkpoint", w.output.checkpoint);
        w.output.loads = o.boolean("loads", w.output.loads);
    }
    if (top.has("parallel")) {
        const JsonReader p = top.child("parallel");
        p.expect_object({"partition", "rebalance_imbalance", "rebalance_interval", "output"});
        w.parallel.partition = p.string("partition", w.parallel.partition);
        if (w.parallel.partition != "rcb")
            p.fail("partition",
                   "must be \"rcb\" (Zoltan's recursive coordinate bisection, the only one yet)");
        w.parallel.rebalance_imbalance =
            p.number("rebalance_imbalance", w.parallel.rebalance_imbalance);
        if (!(w.parallel.rebalance_imbalance >= 1.0 && w.parallel.rebalance_imbalance <= 100.0))
            p.fail("rebalance_imbalance", "must be between 1 and 100");
        w.parallel.rebalance_interval =
            p.integer("rebalance_interval", w.parallel.rebalance_interval);
        if (w.parallel.rebalance_interval < 1 || w.parallel.rebalance_interval > 1000000000)
            p.fail("rebalance_interval", "must be a whole number of steps from 1 to 1e9");
        const std::string output = p.string("output", "gathered");
        if (output == "gathered")
            w.parallel.output = ParallelDef::Output::Gathered;
        else if (output == "per_process")
            w.parallel.output = ParallelDef::Output::PerProcess;
        else
            p.fail("output", "must be \"gathered\" or \"per_process\"");
    }
    // The density last: its default and its checks depend on the coupling and the bodies.
    const bool impulse_bodies = w.coupling.method == CouplingMethod::Impulse && !w.bodies.empty();
    if (top.has("solver")) read_density(top.child("solver"), w.solver, impulse_bodies);
    if (w.fluid.empty() && w.emitters.empty() && w.bodies.empty())
        top.fail("fluid",
                 "the scene has neither fluid nor bodies: give a \"fluid\" block, an "
                 "\"emitters\" entry or a \"bodies\" entry");
    return w;
}

std::string read_scene_file(const std::string& path) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec))
        throw SceneError(path + ": is a folder, not a scene file");
    std::string text;
    switch (read_file(path, text, kMaxSceneFileBytes)) {
        case ReadFile::ok:
            return text;
        case ReadFile::cannot_open:
            throw SceneError(path + ": cannot open scene file");
        case ReadFile::too_large:
            break;
    }
    throw SceneError(path + ": larger than " + human_bytes(double(kMaxSceneFileBytes)) +
                     ", the limit for a scene file");
}

WorldDef load_scene(const std::string& path) {
    return parse_scene(read_scene_file(path), path);
}

}  // namespace buoy
