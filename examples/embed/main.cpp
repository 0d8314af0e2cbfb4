// Embedding Buoy: a scene from a file (or one built in code), advanced in a loop of our
// own, its particle arrays read in place, a body's draft against Archimedes', and one VTK
// frame written. Usage: embed_buoy [SCENE.json] [SECONDS] [OUT.vtu]
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include <buoy/buoy.hpp>

namespace {

// A block of water in a small tank with a ball of half water's density above it.
buoy::WorldDef scene_in_code() {
    buoy::WorldDef def;
    def.source = "scene in code";
    def.solver.particle_spacing = 0.025f;
    def.container.box = {{0.0f, 0.0f, 0.0f}, {0.4f, 0.4f, 0.3f}};
    def.fluid.push_back({{{0.0f, 0.0f, 0.0f}, {0.4f, 0.15f, 0.3f}}, glm::vec3(0.0f)});
    buoy::BodyDef ball;
    ball.name = "ball";
    ball.radius = 0.05f;
    ball.density = 500.0f;
    ball.position = {0.2f, 0.22f, 0.15f};
    def.bodies.push_back(ball);
    return def;
}

}  // namespace

int main(int argc, char** argv) {
    try {
        const buoy::WorldDef scene = argc > 1 ? buoy::load_scene(argv[1]) : scene_in_code();
        const double seconds = argc > 2 ? std::atof(argv[2]) : 0.2;
        buoy::WorldOptions options;
        options.threads = 2;
        buoy::World world(scene, options);
        std::printf("%s: %zu particles, SIMD path %s, Buoy %s\n", scene.source.c_str(),
                    world.size(), world.simd().c_str(), BUOY_VERSION_STRING);
        world.advance_to(seconds, [](const buoy::World& w) {
            if (w.stats().steps % 100 == 0)
                std::printf("  t = %.3f s, %ld steps\n", w.time(), w.stats().steps);
            return true;
        });
        double top = 0.0;
        for (float y : world.y()) top = y > top ? y : top;
        std::printf("t = %.3f s after %ld steps: highest particle at %.3f m\n", world.time(),
                    world.stats().steps, top);
        for (const buoy::BodyView& b : world.bodies())
            std::printf("%s: y = %.4f m, draft %.4f m (Archimedes %s)\n", b.name.c_str(),
                        b.position.y, b.draft,
                        b.archimedes_draft ? std::to_string(*b.archimedes_draft).c_str() : "none");
        if (argc > 3) buoy::write_particles_vtu(world, argv[3]);
        return 0;
    } catch (const buoy::SceneError& e) {
        std::fprintf(stderr, "embed_buoy: %s\n", e.what());
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "embed_buoy: %s\n", e.what());
        return 1;
    }
}
