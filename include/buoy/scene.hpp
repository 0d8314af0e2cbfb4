#pragma once
// Plain description of a simulation, as read from a scene file (docs/scene-format.md).
// Units are SI, y is up. Nothing here allocates particles; sim/simulation.cpp builds from it.
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

#include "buoy/errors.hpp"
#include "buoy/mesh_shape.hpp"

namespace buoy {

struct Aabb {
    glm::vec3 min{0.0f};
    glm::vec3 max{0.0f};
    glm::vec3 extent() const { return max - min; }
    bool contains(glm::vec3 p) const {
        return p.x >= min.x && p.y >= min.y && p.z >= min.z && p.x <= max.x && p.y <= max.y &&
               p.z <= max.z;
    }
};

// The kernel that sums density and the kernel whose gradient drives pressure
// (sph/kernel_pairs.hpp says why these three).
enum class KernelPair { Cubic, Spiky, Poly6Spiky };
enum class EquationOfState { Tait, Linear };
enum class TimeStepMode { Fixed, Cfl };
enum class Slip { Free, NoSlip };
// How WCSPH gets each particle's density: summed from its neighbours' positions every step,
// or carried with the particle and advanced by the continuity equation (sph/wcsph_stages.hpp).
enum class DensityMethod { Summation, Continuity };
// The diffusive term of the continuity density (sph/wcsph_stages.cpp gives the formulas):
// Molteni & Colagrossi 2009 as published, or with Fourtakas et al. 2019's hydrostatic
// correction, which keeps a still column in balance.
enum class DensityDiffusionModel { Fourtakas2019, Molteni2009 };
// Molteni & Colagrossi 2009's and Fourtakas et al. 2019's choice, the default where the key is
// given as an object without "delta".
constexpr float kDefaultDiffusionDelta = 0.1f;
// The surface force (sph/surface_tension.hpp gives the formulas): Müller et al. 2003's
// colour-field force (the design's), a continuum surface force (Brackbill et al. 1992 in
// Morris 2000's SPH form) whose sigma is the physical surface tension, or Akinci, Akinci &
// Teschner 2013's pairwise cohesion and curvature forces with adhesion to the walls.
enum class SurfaceTensionModel { Muller2003, Csf, Akinci2013 };
// The models' names in a scene file (solver.surface_tension.model), in the enum's order.
inline constexpr std::array<const char*, 3> kSurfaceTensionModelNames = {"muller2003", "csf",
                                                                         "akinci2013"};
// The model a name stands for, or none.
inline std::optional<SurfaceTensionModel> surface_tension_model_named(std::string_view name) {
    for (size_t k = 0; k < kSurfaceTensionModelNames.size(); ++k)
        if (name == kSurfaceTensionModelNames[k]) return SurfaceTensionModel(k);
    return std::nullopt;
}
struct DensityDiffusionDef {
    DensityDiffusionModel model = DensityDiffusionModel::Fourtakas2019;
    float delta = 0.0f;  // the term's coefficient; 0: no diffusion
    bool on() const { return delta > 0.0f; }
};

// The divergence-free solver's settings (sph/dfsph_stages.hpp).
struct DfsphDef {
    float density_tolerance = 0.0005f;    // mean (rho - rho0) / rho0 at which the solve stops
    float divergence_tolerance = 0.001f;  // mean dt (D rho / Dt) / rho0 at which it stops
    // Of the density solver: at least 2, as Bender & Koschier 2017 (Algorithm 3). With one
    // correction a step (faster) the warm-started solve left the water ringing vertically,
    // undamped (docs/validation.md has the figures).
    int min_iterations = 2;
    int max_iterations = 100;  // of each solver
    bool warm_start = true;    // start from last step's kappa (Bender & Koschier 2017, sec. 4.3)
    // "pressure": the walls solve for their own pressure (DfsphState::pressure_walls);
    // "mirror": they push with the fluid particle's (Akinci et al. 2012), faster.
    bool pressure_walls = true;
};

// Morris & Monaghan 1997's switch for the artificial viscosity: each particle carries its own
// alpha, raised where the flow compresses and decaying to alpha_min over tau = h_s / (decay c)
// elsewhere (sph/viscosity_switch.hpp gives the law), so that an impact is damped and a
// smooth wave much less.
struct ViscositySwitchDef {
    float alpha_min = 0.0f;
    float alpha_max = 0.1f;
    // l in tau = h_s / (l c): 0.1 to 0.2 in Morris & Monaghan's paper, made for shocks; a
    // water impact compresses far less than a shock, and at 0.2 alpha hardly builds up in one
    // (docs/validation.md, "Artificial viscosity").
    float decay = 0.02f;
};

struct SolverDef {
    std::string method = "wcsph";  // "wcsph" or "dfsph"
    float particle_spacing = 0.02f;
    float support_factor = 2.0f;
    KernelPair kernel = KernelPair::Cubic;
    float rest_density = 1000.0f;
    glm::vec3 gravity{0.0f, -9.81f, 0.0f};
    float viscosity = 0.01f;            // dynamic viscosity mu [Pa s]
    float artificial_viscosity = 0.0f;  // Monaghan's alpha (smoothing-length form)
    // Set: alpha per particle by Morris & Monaghan's switch (artificial_viscosity then unused).
    std::optional<ViscositySwitchDef> viscosity_switch;
    float surface_tension = 0.0f;  // sigma [N/m]; Akinci's gamma for akinci2013; 0: none
    SurfaceTensionModel surface_tension_model = SurfaceTensionModel::Muller2003;
    float adhesion = 0.0f;  // Akinci's beta, the walls' pull on the fluid (akinci2013 only)
    float surface_threshold = 0.0f;  // Müller's: |grad c| [1/m] above which it acts; 0 = default
    std::optional<float> speed_of_sound;  // [m/s]; default 10 x expected max speed
    EquationOfState eos = EquationOfState::Tait;
    float tait_gamma = 7.0f;
    std::optional<float> stiffness;  // linear EOS k [Pa m^3/kg]; default c^2
    TimeStepMode time_step_mode = TimeStepMode::Cfl;
    float cfl = 0.4f;
    float time_step_max = 0.001f;                      // [s]
    float time_step_fixed = 0.0005f;                   // [s], mode "fixed"
    DensityMethod density = DensityMethod::Summation;  // WCSPH only
    DensityDiffusionDef density_diffusion;             // with continuity density only
    DfsphDef dfsph;
    bool is_dfsph() const { return method == "dfsph"; }
    bool carries_density() const { return density == DensityMethod::Continuity; }
};

// The tank shaken back and forth along an axis (boundary/tank_motion.hpp): its displacement
// from the start position is amplitude (1 - cos 2 pi frequency (t - start)) along `axis`, for
// `cycles` periods from `start` (for ever when unset); it starts and stops at rest.
struct TankMotionDef {
    glm::dvec3 axis{1.0, 0.0, 0.0};  // unit length
    double amplitude = 0.0;          // [m]
    double frequency = 1.0;          // [Hz]
    double start = 0.0;              // [s]
    std::optional<double> cycles;    // a multiple of 0.5: the tank ends at rest

    double angular_frequency() const { return 2.0 * std::numbers::pi * frequency; }
    // The largest speed and acceleration the motion reaches (for the defaults that scale with
    // them, and the loader's checks).
    double peak_speed() const { return amplitude * angular_frequency(); }
    double peak_acceleration() const {
        return amplitude * angular_frequency() * angular_frequency();
    }
};

struct ContainerDef {
    Aabb box{{0.0f, 0.0f, 0.0f}, {1.0f, 1.0f, 0.5f}};
    bool open_top = true;
    Slip slip = Slip::Free;
    std::optional<TankMotionDef> motion;  // a still tank when unset
};

// A block of fluid at rest density on the cubic lattice: a box, or the ellipsoid (a ball
// where its radii are equal) inscribed in `box` where radii are > 0.
struct FluidBlockDef {
    Aabb box;
    glm::vec3 velocity{0.0f};
    glm::vec3 radii{0.0f};  // the ellipsoid's semi-axes along x, y, z; 0: a box

    bool is_ellipsoid() const { return radii.x > 0.0f; }
    glm::vec3 centre() const { return 0.5f * (box.min + box.max); }
    bool contains(glm::vec3 p) const {
        if (!is_ellipsoid()) return box.contains(p);
        const glm::vec3 d = (p - centre()) / radii;
        return d.x * d.x + d.y * d.y + d.z * d.z <= 1.0f;
    }
    double volume() const {
        if (is_ellipsoid())
            return 4.0 / 3.0 * 3.14159265358979 * double(radii.x) * radii.y * radii.z;
        const glm::vec3 e = box.extent();
        return double(e.x) * double(e.y) * double(e.z);
    }
};

struct EmitterDef {
    glm::vec3 position{0.0f};
    glm::vec3 direction{0.0f, -1.0f, 0.0f};
    float radius = 0.05f;
    float speed = 1.0f;
    long max_particles = 5000;
    double rate = 0.0;  // particles per second; 0 = the nozzle's full rate, speed pi r^2 / s^3
    double start = 0.0;
    double stop = std::numeric_limits<double>::infinity();
};

struct ObstacleDef {
    Aabb box;
};

enum class ProbeType { Height, Pressure };
// How a height probe reads the surface: Column, the top of the water connected to the floor
// under the point (scanning up from the floor, as a wave gauge standing in the water reads);
// Highest, the highest point above it where the colour field reaches 0.5 (spray and sheets
// thrown over the point count).
enum class HeightMode { Column, Highest };
// True when p lies in one of the obstacles grown by `pad` on every side.
inline bool inside_any(const std::vector<ObstacleDef>& obstacles, glm::vec3 p, float pad = 0.0f) {
    for (const auto& o : obstacles)
        if (Aabb{o.box.min - pad, o.box.max + pad}.contains(p)) return true;
    return false;
}

struct ProbeDef {
    std::string name;
    ProbeType type = ProbeType::Height;
    glm::vec3 position{0.0f};  // height probes use (x, z) = (position.x, position.z)
    HeightMode height_mode = HeightMode::Column;
    // A pressure sensor's round face: its diameter [m] (0: a point probe) and the unit normal
    // of the wall it sits on; the probe reads the pressure averaged over the face.
    float diameter = 0.0f;
    glm::vec3 normal{0.0f};
};

enum class BodyShape { Sphere, Box, Mesh };

// A rigid body (docs/scene-format.md, "bodies"). Exactly one of density and mass is given;
// the other follows from the shape's volume.
struct BodyDef {
    std::string name;
    BodyShape shape = BodyShape::Sphere;
    float radius = 0.0f;                    // sphere [m]
    glm::vec3 size{0.0f};                   // box edge lengths in the body frame [m]
    std::shared_ptr<const MeshShape> mesh;  // mesh: the closed surface read from the OBJ file
    std::string mesh_file;                  // mesh: the file as the scene names it
    float density = 0.0f;                   // [kg/m^3]
    glm::vec3 position{0.0f};               // centre of mass [m]
    glm::quat orientation{1.0f, 0.0f, 0.0f, 0.0f};  // body to world
    glm::vec3 velocity{0.0f};                       // [m/s]
    glm::vec3 angular_velocity{0.0f};               // [rad/s]
    bool dynamic = true;       // false: fixed in place (the fluid flows around it)
    double hold_until = 0.0;   // held in place (but coupled) until this time [s]
    float friction = 0.5f;     // contact friction with bodies and walls (Bullet)
    float restitution = 0.2f;  // contact restitution with bodies and walls (Bullet)
    // Akinci's beta between this body and the fluid (akinci2013 only); unset: the walls'.
    std::optional<float> adhesion;

    float volume() const {
        if (shape == BodyShape::Mesh) return mesh->volume;
        return shape == BodyShape::Sphere ? 4.18879020f * radius * radius * radius
                                          : size.x * size.y * size.z;
    }
    // Radius of a sphere about the centre of mass that holds the whole body.
    float bounding_radius() const {
        if (shape == BodyShape::Mesh) return mesh->bounding_radius;
        return shape == BodyShape::Sphere ? radius : 0.5f * std::sqrt(glm::dot(size, size));
    }
    // True when the world point p lies inside the body grown by pad.
    bool contains(glm::vec3 p, float pad = 0.0f) const {
        const glm::vec3 d = p - position;
        const float reach = bounding_radius() + pad;
        if (glm::dot(d, d) > reach * reach) return false;
        const glm::vec3 local = glm::inverse(orientation) * d;
        if (shape == BodyShape::Mesh) {
            glm::vec3 normal;
            return mesh->signed_distance(local, normal) <= pad;
        }
        if (shape == BodyShape::Sphere) {
            const float r = radius + pad;
            return local.x * local.x + local.y * local.y + local.z * local.z <= r * r;
        }
        // Box: within pad of it (Euclidean, as for a mesh).
        const glm::vec3 q = glm::max(glm::abs(local) - 0.5f * size, glm::vec3(0.0f));
        return glm::dot(q, q) <= pad * pad;
    }
};

enum class CouplingMethod { Pressure, Impulse };

struct CouplingDef {
    CouplingMethod method = CouplingMethod::Pressure;
    Slip slip = Slip::NoSlip;  // pressure coupling: fluid viscosity against body surfaces
    float restitution = 0.0f;  // impulse coupling: normal restitution of a particle hit
};

struct OutputDef {
    double fps = 30.0;
    // probes.csv's rows per simulated second, each the mean of the values taken at every
    // step's start within its interval (io/probe_means.hpp); 0: a row of instantaneous values
    // with each frame.
    double probe_fps = 0.0;
    bool particles = true;   // "vtk" or "none"
    bool checkpoint = true;  // checkpoint.bin after each frame, for buoy run --resume
    bool loads = true;       // loads.csv: the fluid's force on the container per frame
};

// How a run split over processes (mpirun, docs/parallel.md) shares the grid out; a single
// run reads none of it.
struct ParallelDef {
    // "rcb": Zoltan's recursive coordinate bisection (the only partition for now).
    std::string partition = "rcb";
    // A new partition when the most particles on one process exceed the mean by this factor,
    double rebalance_imbalance = 1.1;
    // checked every this many steps.
    long rebalance_interval = 20;
    // What a split run's processes write for the particle frames and the checkpoints: rank 0
    // gathers the fluid and writes one file of each (Gathered), or every process writes its
    // own piece, listed by rank 0 (PerProcess: `.pvtu` frames, checkpoint pieces).
    enum class Output { Gathered, PerProcess } output = Output::Gathered;
};

// A whole scene. Its parts' defaults are the scene format's.
struct WorldDef {
    std::string source;  // file the scene came from (for messages)
    double duration = 2.0;
    SolverDef solver;
    ContainerDef container;
    std::vector<FluidBlockDef> fluid;
    std::vector<EmitterDef> emitters;
    std::vector<ObstacleDef> obstacles;
    std::vector<ProbeDef> probes;
    std::vector<BodyDef> bodies;
    CouplingDef coupling;
    OutputDef output;
    ParallelDef parallel;
};

// The JSON text of a scene compiled into the library, or nothing when `name` is not one:
// "seed20k", the design's 20,000-particle dam break with a ball, for benchmarks.
std::optional<std::string> builtin_scene_json(const std::string& name);
// The built-in scenes' names, comma-separated.
std::string builtin_scene_names();

// A nozzle above the tank's centre, pointing down, for pouring into a scene that has none
// (the viewer's Up key, World::pour).
EmitterDef pour_nozzle(const WorldDef& scene);

// Particles (fluid and walls together) and grid cells a scene may have: they are counted in
// 32-bit indices.
constexpr double kMaxParticles = 2.0e9;

// Arrays and objects nest at most this deep in a scene (a file, a text, a Python dict): deeper
// input is refused with a SceneError naming the line and column, before it is parsed.
constexpr size_t kMaxSceneNesting = 256;

// The largest scene file and OBJ mesh file read (a device such as /dev/zero never ends):
// larger ones are refused with a SceneError naming the file and the limit.
constexpr size_t kMaxSceneFileBytes = size_t(256) << 20;
constexpr size_t kMaxMeshFileBytes = size_t(256) << 20;
// A mesh body's triangles, and the point-triangle tests its sampling makes (every lattice point
// of its bounding box against every triangle, at solver.particle_spacing): about a minute of
// one core at this many. More is refused with a SceneError naming bodies[i].mesh.
constexpr size_t kMaxMeshTriangles = 1000000;
constexpr double kMaxMeshSampleTests = 2e9;

// Parses and validates a scene's JSON text (docs/scene-format.md); `file` names it in
// messages. Throws SceneError naming the file, the key path and the value.
WorldDef parse_scene(const std::string& text, const std::string& file);
// Reads and parses a scene file; a mesh body's OBJ file is read relative to it. Throws
// SceneError.
WorldDef load_scene(const std::string& path);

}  // namespace buoy
