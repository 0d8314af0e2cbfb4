#pragma once
// What the scene fuzzer (tests/fuzz/scene_fuzzer.cpp) does with each input, shared with the
// replay test (tests/fuzz_replay_test.cpp) that runs the inputs it once found in every build:
// parse the text as a scene, build the world, take a few steps, read the probes and write a
// frame (and, when asked, resume a copy from the saved state and compare the next step). Bad
// input may end in SceneError (the command's exit 2) or, once running, in
// SimulationError (its blow-up message); anything else (a crash, a sanitizer report, another
// exception) is a defect.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <unistd.h>

#include "buoy/scene.hpp"
#include "io/csv_writer.hpp"
#include "io/probe_means.hpp"
#include "io/vtk_writer.hpp"
#include "scene/scene_loader.hpp"
#include "sim/simulation.hpp"

namespace buoy::fuzz {

// Lattice sites of the container at the scene's spacing: the fuzzer builds only worlds up to
// this many, so that each input takes milliseconds (a large valid scene is not a defect).
inline double container_sites(const WorldDef& def) {
    const glm::vec3 e = def.container.box.extent() / def.solver.particle_spacing;
    return double(e.x + 1.0f) * double(e.y + 1.0f) * double(e.z + 1.0f);
}

// Returns how far the input got: 0 refused by the loader, 1 too large to build here,
// 2 refused by the world, 3 built and stepped (or stopped by a blow-up).
inline int exercise_scene(const std::string& text, const std::string& file, double max_sites = 2e5,
                          int steps = 3, bool check_resume = false) {
    WorldDef def;
    try {
        def = parse_scene(text, file);
    } catch (const SceneError&) {
        return 0;
    }
    const double sites = container_sites(def);
    if (!(sites <= max_sites)) return 1;
    for (const BodyDef& b : def.bodies) {
        const double r = b.bounding_radius() / def.solver.particle_spacing;
        if (!(r * r <= max_sites)) return 1;  // its surface samples
    }
    try {
        Simulation world(def);
        // output.probe_fps: the rows of means the command writes, into a scratch file.
        std::optional<ProbeMeans> means;
        std::optional<CsvWriter> rows;
        const std::string rows_path = std::filesystem::temp_directory_path() /
                                      ("buoy_fuzz_probes_" + std::to_string(getpid()) + ".csv");
        if (def.output.probe_fps > 0.0) {
            rows.emplace(rows_path, std::vector<std::string>(def.probes.size() + 1, "v"));
            means.emplace(def.output.probe_fps, def.probes.size());
            world.set_step_start_observer(
                [&] { means->add(world.time(), world.probe_values(), *rows); });
        }
        for (int k = 0; k < steps; ++k) world.step(1e-3);
        world.set_step_start_observer(nullptr);
        if (means) {
            means->finish(world.time(), world.probe_values(), *rows);
            const std::string saved = means->save();
            ProbeMeans(def.output.probe_fps, def.probes.size()).restore(saved);
            rows.reset();
            std::filesystem::remove(rows_path);
        }
        (void)world.probe_values();
        (void)fluid_to_vtu(world.fluid());
        if (check_resume) {
            // What --resume does: a world built anew from the saved state must take the same
            // next step, bit for bit (without bodies: Bullet's contact caches are not saved).
            Simulation resumed(def);
            resumed.restore_state(world.save_state());
            world.step(1e-3);
            resumed.step(1e-3);
            const FluidState& a = world.fluid();
            const FluidState& b = resumed.fluid();
            const bool same = a.x == b.x && a.y == b.y && a.z == b.z && a.vx == b.vx &&
                              a.vy == b.vy && a.vz == b.vz && a.id == b.id &&
                              world.time() == resumed.time();
            if (!same && def.bodies.empty()) std::abort();  // the fuzzer's report
        }
    } catch (const SceneError&) {
        return 2;
    } catch (const SimulationError&) {
    }
    return 3;
}

}  // namespace buoy::fuzz
