// One scene split over the processes of an mpirun launch with Buoy::parallel: every process
// builds its part of the World (its share of the fluid) and splits it; each then steps its
// own region, and the processes together take one process's steps. Rank 0 prints the whole
// fluid's particle count, each body's pose and a checksum of the fluid's positions over all
// processes, which are the same for any number of processes on the scalar path.
// Usage: mpirun -np N embed_split SCENE.json [SECONDS]
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <vector>

#include <mpi.h>

#include <buoy/buoy.hpp>
#include <buoy/parallel.hpp>

int main(int argc, char** argv) {
    int provided = 0;
    MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
    int code = 0;
    try {
        if (argc < 2) throw buoy::SceneError("usage: embed_split SCENE.json [SECONDS]");
        const double seconds = argc > 2 ? std::atof(argv[2]) : 0.1;
        buoy::WorldOptions options;
        options.threads = 1;
        options.simd = "scalar";  // the reference path: the same bits on any process count
        // Each process makes only its own share of the fluid.
        MPI_Comm_rank(MPI_COMM_WORLD, &options.part);
        MPI_Comm_size(MPI_COMM_WORLD, &options.parts);
        buoy::World world(buoy::load_scene(argv[1]), options);
        buoy::SplitWorld split(world, MPI_COMM_WORLD);
        world.advance_to(seconds);
        // Between steps the arrays hold this process's own particles.
        double mine = 0.0, all = 0.0;
        for (size_t i = 0; i < world.size(); ++i)
            mine += double(world.x()[i]) + double(world.y()[i]) + double(world.z()[i]);
        MPI_Reduce(&mine, &all, 1, MPI_DOUBLE, MPI_SUM, 0, MPI_COMM_WORLD);
        const long particles = split.total_particles();
        // Collective too: measuring the drafts refreshes the world.
        const std::vector<buoy::BodyView> bodies = world.bodies();
        if (split.rank() == 0) {
            std::printf("%d processes: t = %.3f s after %ld steps, %ld particles\n",
                        split.processes(), world.time(), world.stats().steps, particles);
            // The positions' sum, rounded far above the order of the sum's terms.
            std::printf("positions' sum: %.6f m\n", all);
            for (const buoy::BodyView& b : bodies)
                std::printf("%s: y = %.6f m\n", b.name.c_str(), b.position.y);
        }
    } catch (const buoy::SceneError& e) {
        std::fprintf(stderr, "embed_split: %s\n", e.what());
        code = 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "embed_split: %s\n", e.what());
        code = 1;
    }
    MPI_Finalize();
    return code;
}
