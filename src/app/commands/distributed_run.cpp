#include "app/commands/distributed_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <numeric>

#include <omp.h>
#include <nlohmann/json.hpp>

#include "app/commands/frame_records.hpp"
#include "app/commands/interrupts.hpp"
#include "app/commands/mpi_start.hpp"
#include "base/state_stream.hpp"
#include "bodies/body_surface.hpp"
#include "boundary/container_surface.hpp"
#include "io/atomic_file.hpp"
#include "io/checkpoint.hpp"
#include "io/csv_writer.hpp"
#include "io/frame_files.hpp"
#include "io/probe_means.hpp"
#include "io/progress.hpp"
#include "io/run_tables.hpp"
#include "io/vtk_writer.hpp"
#include "render/offscreen_recorder.hpp"
#include "scene/scene_loader.hpp"
#include "sim/advance.hpp"
#include "sim/fluid_exchange.hpp"
#include "sim/probe_readings.hpp"
#include "sim/simulation.hpp"

#ifdef BUOY_WITH_MPI
#include "parallel/halo_exchange.hpp"
#endif

namespace buoy {

#ifndef BUOY_WITH_MPI

int distributed_run_command(const RunOptions&, const MpiLaunch& launch, int*, char***) {
    return report_built_without_mpi(launch);
}

#else

namespace {

// One particle of a gathered frame, with the cell it is sorted into.
struct FrameParticle {
    float x, y, z, vx, vy, vz, density, pressure;
    float carried[FluidExchange::kMaxCarried];  // Simulation::carried_arrays(), in its order
    uint32_t id, cell;
};

// The whole fluid on rank 0, and the arrays the world carries beside it (each empty where
// the world has none).
struct GatheredFluid {
    FluidState fluid;
    std::vector<ParticleFloats> carried;  // Simulation::carried_arrays(), in its order
};

// This process's owned particles, in its order (that of its cells), each with its cell; with
// `within`, only those inside one of its boxes. `made`: a bit for each carried array that
// the world has made (every one is, after the first step; the others are gathered as 0).
std::vector<FrameParticle> owned_frame_particles(const Simulation& world, uint32_t& made,
                                                 const std::vector<Aabb>* within = nullptr) {
    const FluidState& f = world.fluid();
    const std::vector<const ParticleFloats*> carried = world.carried_arrays();
    if (carried.size() > FluidExchange::kMaxCarried)
        throw std::logic_error("owned_frame_particles: more carried arrays than a particle holds");
    made = 0;
    for (size_t k = 0; k < carried.size(); ++k)
        if (carried[k]->size() == f.size()) made |= 1u << k;
    std::vector<FrameParticle> mine;
    mine.reserve(within ? 0 : f.size());
    for (size_t i = 0; i < f.size(); ++i) {
        if (world.is_ghost(i)) continue;
        if (within && std::none_of(within->begin(), within->end(), [&](const Aabb& box) {
                return box.contains({f.x[i], f.y[i], f.z[i]});
            }))
            continue;
        FrameParticle p{f.x[i],       f.y[i],        f.z[i], f.vx[i], f.vy[i], f.vz[i],
                        f.density[i], f.pressure[i], {},     f.id[i], 0};
        for (size_t k = 0; k < carried.size(); ++k)
            p.carried[k] = made >> k & 1u ? (*carried[k])[i] : 0.0f;
        world.grid().key_of(p.x, p.y, p.z, p.cell);  // sorted: inside the grid
        mine.push_back(p);
    }
    return mine;
}

// The processes' particles, all[begins[q], begins[q + 1]) process q's in its order, merged
// by cell into the order a single process holds them in after its re-sort (each process's
// are in that order within its own cells, and a cell has one owner).
GatheredFluid merge_by_cell(const std::vector<FrameParticle>& all,
                            const std::vector<size_t>& begins, float mass, size_t carried,
                            uint32_t made) {
    const size_t parts = begins.size() - 1;
    std::vector<size_t> head(begins.begin(), begins.end() - 1);
    GatheredFluid gathered;
    FluidState& out = gathered.fluid;
    out.mass = mass;
    out.resize(all.size());
    gathered.carried.resize(carried);
    for (size_t k = 0; k < carried; ++k)
        if (made >> k & 1u) gathered.carried[k].resize(all.size());
    for (size_t i = 0; i < all.size(); ++i) {
        size_t pick = parts;
        for (size_t q = 0; q < parts; ++q)
            if (head[q] < begins[q + 1] &&
                (pick == parts || all[head[q]].cell < all[head[pick]].cell))
                pick = q;
        const FrameParticle& p = all[head[pick]++];
        out.x[i] = p.x, out.y[i] = p.y, out.z[i] = p.z;
        out.vx[i] = p.vx, out.vy[i] = p.vy, out.vz[i] = p.vz;
        out.density[i] = p.density, out.pressure[i] = p.pressure, out.id[i] = p.id;
        for (size_t k = 0; k < carried; ++k)
            if (made >> k & 1u) gathered.carried[k][i] = p.carried[k];
    }
    return gathered;
}

// The owned particles of every process on rank 0, in the order a single process holds them
// after its re-sort, so that probes read the same sums and frames hold the same bytes; an
// empty state elsewhere. With `within`, only those inside one of its boxes.
GatheredFluid gather_fluid(const Simulation& world, MPI_Comm comm, int rank, int size,
                           const std::vector<Aabb>* within = nullptr) {
    uint32_t made = 0;  // rank 0's (the same everywhere: the processes step alike)
    const std::vector<FrameParticle> mine = owned_frame_particles(world, made, within);
    const int bytes = int(mine.size() * sizeof(FrameParticle));
    std::vector<int> counts(static_cast<size_t>(size)), offsets(static_cast<size_t>(size));
    MPI_Gather(&bytes, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, comm);
    std::vector<FrameParticle> all;
    if (rank == 0) {
        size_t total = 0;
        for (int q = 0; q < size; ++q)
            offsets[size_t(q)] = int(total), total += size_t(counts[size_t(q)]);
        all.resize(total / sizeof(FrameParticle));
    }
    MPI_Gatherv(mine.data(), bytes, MPI_BYTE, all.data(), counts.data(), offsets.data(), MPI_BYTE,
                0, comm);
    if (rank != 0) return {};
    std::vector<size_t> begins{0};
    for (int q = 0; q < size; ++q)
        begins.push_back(begins.back() + size_t(counts[size_t(q)]) / sizeof(FrameParticle));
    return merge_by_cell(all, begins, world.fluid().mass, world.carried_arrays().size(), made);
}

// parallel.output "per_process": this process's piece of a frame (its owned particles, as a
// single process writes its fluid) and of the checkpoint (what gather_fluid would send).
FluidState owned_fluid(const Simulation& world, const std::vector<FrameParticle>& mine) {
    return merge_by_cell(mine, {0, mine.size()}, world.fluid().mass, 0, 0).fluid;
}

std::string piece_particles(const std::vector<FrameParticle>& mine, uint32_t made) {
    StateWriter out;
    out.value(made), out.array(mine);
    return out.bytes();
}

// Piece k of the checkpoint `c` (parallel.output "per_process"): its particles, and which
// carried arrays it holds. Throws std::runtime_error (what is wrong, with the piece's path)
// where it is missing, damaged or of another checkpoint.
std::vector<FrameParticle> read_piece(const Checkpoint& c, const std::string& folder, uint32_t k,
                                      uint64_t fingerprint, uint32_t& made) {
    const std::string path = folder + "/" + checkpoint_piece_name(k, c.piece_set);
    std::vector<FrameParticle> part;
    try {
        const CheckpointPiece piece = read_checkpoint_piece_file(path);
        if (piece.scene_fingerprint != fingerprint || piece.frames != c.frame_times.size() ||
            piece.piece != k || piece.pieces != c.pieces)
            throw std::runtime_error("a piece of another checkpoint (its frame or its run)");
        StateReader in(piece.particles);
        in.value(made), in.array(part);
        if (!in.at_end()) throw std::runtime_error("bytes after its particles");
    } catch (const std::runtime_error& e) {
        throw std::runtime_error(path + ": " + e.what());
    }
    return part;
}

// The pieces of the checkpoint `c` gathered again: its world with the particles of every
// piece, merged by cell as gather_fluid merges them (a resume on another number of
// processes). Throws std::runtime_error as read_piece does.
std::string world_from_pieces(const Checkpoint& c, const std::string& folder, uint64_t fingerprint,
                              const Simulation& world) {
    std::vector<FrameParticle> all;
    std::vector<size_t> begins{0};
    uint32_t made = ~0u;  // where a piece has particles, it knows which arrays are made
    for (uint32_t k = 0; k < c.pieces; ++k) {
        uint32_t made_here = 0;
        const std::vector<FrameParticle> part = read_piece(c, folder, k, fingerprint, made_here);
        if (!part.empty()) made &= made_here;
        all.insert(all.end(), part.begin(), part.end());
        begins.push_back(all.size());
    }
    const GatheredFluid gathered =
        merge_by_cell(all, begins, world.fluid().mass, world.carried_arrays().size(), made);
    return world.state_with_fluid(c.world, gathered.fluid, gathered.carried);
}

// Where the probes read particles (sph/probes.cpp): within the support radius of a pressure
// probe's point or face, or of a height probe's vertical line; a spacing wider for safety.
std::vector<Aabb> probe_reach(const WorldDef& def, const FluidParams& params) {
    const float reach = params.kernel.h + params.spacing;
    const float tall = std::numeric_limits<float>::max();
    std::vector<Aabb> boxes;
    for (const ProbeDef& p : def.probes) {
        if (p.type == ProbeType::Pressure) {
            const glm::vec3 r(reach + 0.5f * p.diameter);
            boxes.push_back({p.position - r, p.position + r});
        } else {
            boxes.push_back({{p.position.x - reach, -tall, p.position.z - reach},
                             {p.position.x + reach, tall, p.position.z + reach}});
        }
    }
    return boxes;
}

// The probes' values on rank 0 (empty elsewhere) from the particles they read: each process's
// owned particles within their reach, gathered, read as one process reads its whole fluid.
std::vector<double> split_probe_values(const Simulation& world, const std::vector<Aabb>& reach,
                                       MPI_Comm comm, int rank, int size) {
    const FluidState near = gather_fluid(world, comm, rank, size, &reach).fluid;
    if (rank != 0) return {};
    SortPlan plan;
    CellRanges cells;
    plan_cell_sort(world.grid(), near.x, near.y, near.z, plan, cells,
                   world.options().simd);  // (in cell order already: the ranges)
    return probe_row(world.def(), world.time(),
                     read_probes(world.def(), world.params(), world.grid(), cells, near));
}

// Every process moves the bodies from the same forces: they must agree to the bit. Throws
// std::runtime_error where they do not.
void check_bodies_agree(const RigidBodies& bodies, MPI_Comm comm) {
    std::vector<double> mine;
    for (size_t k = 0; k < bodies.size(); ++k) {
        const BodyState& b = bodies.state(k);
        mine.insert(mine.end(),
                    {b.position.x, b.position.y, b.position.z, b.orientation.w, b.orientation.x,
                     b.orientation.y, b.orientation.z, b.velocity.x, b.velocity.y, b.velocity.z});
    }
    std::vector<double> first = mine;
    MPI_Bcast(first.data(), int(first.size()), MPI_DOUBLE, 0, comm);
    int same = std::equal(mine.begin(), mine.end(), first.begin()) ? 1 : 0, all = 0;
    MPI_Allreduce(&same, &all, 1, MPI_INT, MPI_MIN, comm);
    if (!all) throw std::runtime_error("the processes' rigid bodies disagree");
}

// Rank 0 says it; every process returns the same status.
int bad_input(int rank, const std::string& message) {
    if (rank == 0) std::fprintf(stderr, "buoy: %s\n", message.c_str());
    return kExitBadInput;
}

// On rank 0, the first of the processes' messages that is not empty ("" elsewhere).
std::string first_problem(MPI_Comm comm, int rank, int size, const std::string& mine) {
    const int length = int(mine.size());
    std::vector<int> lengths(size_t(size), 0), offsets(size_t(size), 0);
    MPI_Gather(&length, 1, MPI_INT, lengths.data(), 1, MPI_INT, 0, comm);
    int total = 0;
    for (int q = 0; q < size; ++q) offsets[size_t(q)] = total, total += lengths[size_t(q)];
    std::string all(size_t(rank == 0 ? total : 0), ' ');
    MPI_Gatherv(mine.data(), length, MPI_CHAR, all.data(), lengths.data(), offsets.data(), MPI_CHAR,
                0, comm);
    for (int q = 0; rank == 0 && q < size; ++q)
        if (lengths[size_t(q)] > 0)
            return all.substr(size_t(offsets[size_t(q)]), size_t(lengths[size_t(q)]));
    return "";
}

// A resume on as many processes as wrote the pieces of `c`: each process's own piece, as its
// part's state (Simulation::restore_state with own_part), so that no process reads the whole
// fluid. nullopt on every process where a piece is missing or damaged, after rank 0 has named
// the first.
std::optional<std::string> own_piece_state(const Checkpoint& c, const std::string& checkpoint_path,
                                           uint64_t fingerprint, const Simulation& world,
                                           MPI_Comm comm, int rank, int size) {
    std::vector<FrameParticle> part;
    uint32_t made_here = 0;
    std::string problem;
    try {
        part = read_piece(c, std::filesystem::path(checkpoint_path).parent_path().string(),
                          uint32_t(rank), fingerprint, made_here);
    } catch (const std::runtime_error& e) {
        problem = e.what();
    }
    const std::string first = first_problem(comm, rank, size, problem);
    int ok = problem.empty() ? 1 : 0, all_ok = 0;
    MPI_Allreduce(&ok, &all_ok, 1, MPI_INT, MPI_MIN, comm);
    if (!all_ok) {
        bad_input(rank, "--resume: " + checkpoint_path + ": cannot continue from it: " + first);
        return std::nullopt;
    }
    // Which carried arrays are made: what every piece with particles says.
    uint32_t mine = part.empty() ? ~0u : made_here, made = 0;
    MPI_Allreduce(&mine, &made, 1, MPI_UINT32_T, MPI_BAND, comm);
    const GatheredFluid own = merge_by_cell(part, {0, part.size()}, world.fluid().mass,
                                            world.carried_arrays().size(), made);
    return world.state_with_fluid(c.world, own.fluid, own.carried);
}

long sum_over(MPI_Comm comm, long value) {
    long total = 0;
    MPI_Allreduce(&value, &total, 1, MPI_LONG, MPI_SUM, comm);
    return total;
}

double sum_over(MPI_Comm comm, double value) {
    double total = 0.0;
    MPI_Allreduce(&value, &total, 1, MPI_DOUBLE, MPI_SUM, comm);
    return total;
}

void write_summary(const std::string& path, const Simulation& world, const HaloExchange& exchange,
                   MPI_Comm comm, int rank, int size, const std::string& status,
                   const std::string& message, double wall_seconds, size_t frames, int threads) {
    // Collective figures first, on every process.
    const long owned = long(world.owned_particles());
    std::vector<long> per_process(static_cast<size_t>(size));
    MPI_Gather(&owned, 1, MPI_LONG, per_process.data(), 1, MPI_LONG, 0, comm);
    const long walls = long(world.boundary().size());
    std::vector<long> walls_per_process(size_t(size), 0);
    MPI_Gather(&walls, 1, MPI_LONG, walls_per_process.data(), 1, MPI_LONG, 0, comm);
    const long cells = long(world.cells_grid().cell_count());
    std::vector<long> cells_per_process(size_t(size), 0);
    MPI_Gather(&cells, 1, MPI_LONG, cells_per_process.data(), 1, MPI_LONG, 0, comm);
    const RunStatistics& s = world.stats();
    const ExchangeStatistics& e = exchange.stats();
    const long lost = sum_over(comm, s.particles_lost);
    const long corrections = sum_over(comm, s.wall_corrections);
    const long ghosts = sum_over(comm, e.ghosts);
    const double ghosts_total = sum_over(comm, double(e.ghosts_total));
    const double bytes = sum_over(comm, e.bytes_sent);
    const long migrated = sum_over(comm, e.migrated);
    double waiting = 0.0;
    MPI_Reduce(&e.seconds_waiting, &waiting, 1, MPI_DOUBLE, MPI_MAX, 0, comm);
    if (rank != 0) return;
    const long particles = std::accumulate(per_process.begin(), per_process.end(), 0L);
    const double mean = double(particles) / double(size);
    const long most = *std::max_element(per_process.begin(), per_process.end());
    const double exchanges = std::max(1.0, double(e.exchanges));
    nlohmann::ordered_json j;
    j["status"] = status;
    if (!message.empty()) j["message"] = message;
    j["scene"] = world.def().source;
    j["particles"] = particles;
    j["initial_particles"] = world.initial_particles();
    j["emitted_particles"] = world.emitted_particles();  // (the nozzles run alike everywhere)
    j["particles_lost"] = lost;
    j["boundary_particles"] = world.walls_in_scene();
    add_run_figures(j, world, frames, wall_seconds, threads);
    add_solver_figures(j, world);
    add_step_figures(j, world, corrections);
    const RigidBodies& bodies = world.bodies();
    if (!bodies.empty()) {
        nlohmann::ordered_json list = nlohmann::json::array();
        for (size_t k = 0; k < bodies.size(); ++k) {
            const BodyState& b = bodies.state(k);
            const glm::dvec3 f = bodies.fluid_force(k);
            list.push_back({{"name", bodies.def(k).name},
                            {"mass", bodies.mass(k)},
                            {"position", {b.position.x, b.position.y, b.position.z}},
                            {"velocity", {b.velocity.x, b.velocity.y, b.velocity.z}},
                            {"fluid_force", {f.x, f.y, f.z}}});
        }
        j["bodies"] = list;
    }
    j["processes"] = size;
    j["partition"] = {
        {"method", "rcb"},
        {"output", world.def().parallel.output == ParallelDef::Output::PerProcess ? "per_process"
                                                                                  : "gathered"},
        {"particles_per_process", per_process},
        {"imbalance", mean > 0.0 ? double(most) / mean : 1.0},
        {"halo_particles", ghosts},
        {"boundary_particles_per_process", walls_per_process},
        {"grid_cells", world.grid().cell_count()},
        {"grid_cells_per_process", cells_per_process},
        {"halo_particles_per_step", ghosts_total / exchanges},
        {"bytes_sent_per_step", bytes / exchanges},
        {"migrated_particles", migrated},
        {"rebalances", e.rebalances},
        {"largest_share_waiting", wall_seconds > 0.0 ? waiting / wall_seconds : 0.0}};
    write_file_atomically(path, j.dump(2) + "\n");
}

// Rank 0's checkpoint of --resume, checked as a single run checks it (run_command.cpp), or
// nullopt on every process after rank 0 has said why not; its world's bytes (with the
// particles of its pieces, where it is in pieces) and its frames' times go to every process.
std::optional<Checkpoint> read_shared_checkpoint(const std::string& path, const std::string& scene,
                                                 uint64_t fingerprint, const WorldDef& def,
                                                 const Simulation& world, MPI_Comm comm, int rank) {
    int size = 1;
    MPI_Comm_size(comm, &size);
    Checkpoint c;
    std::string problem;
    if (rank == 0) {
        std::error_code ec;
        if (!std::filesystem::is_regular_file(path, ec)) {
            problem = "--resume: " + path +
                      ": no checkpoint there (it is written with each frame of a run unless the "
                      "scene's output.checkpoint is false; --out names the run's folder)";
        } else {
            try {
                c = read_checkpoint_file(path);
                if (c.scene_fingerprint != fingerprint)
                    problem = "--resume: " + path + " was written for another version of " + scene +
                              ": a run continues only with the scene it began with";
                else if (!c.frame_times.empty() && c.frame_times.back() >= def.duration - 1e-9)
                    problem = "--resume: " + path +
                              " is at t = " + std::to_string(c.frame_times.back()) +
                              " s, and the run ends at " + std::to_string(def.duration) +
                              " s: give a longer --duration";
                else if (c.pieces > 0 && c.pieces != uint32_t(size))
                    // parallel.output "per_process" on another number of processes: the
                    // pieces' particles, merged here (on as many, each reads its own)
                    c.world = world_from_pieces(
                        c, std::filesystem::path(path).parent_path().string(), fingerprint, world);
            } catch (const std::runtime_error& e) {
                problem = "--resume: " + path + ": cannot continue from it: " + e.what();
            }
        }
    }
    long length = problem.empty() ? long(c.world.size()) : -1;
    MPI_Bcast(&length, 1, MPI_LONG, 0, comm);
    if (length < 0) {
        bad_input(rank, problem);
        return std::nullopt;
    }
    c.world.resize(size_t(length));
    MPI_Bcast(c.world.data(), int(length), MPI_BYTE, 0, comm);
    uint32_t pieces[2] = {c.pieces, c.piece_set};
    MPI_Bcast(pieces, 2, MPI_UINT32_T, 0, comm);
    c.pieces = pieces[0], c.piece_set = pieces[1];
    // Every process counts the frames written (the run goes on from the next).
    long frames = long(c.frame_times.size());
    MPI_Bcast(&frames, 1, MPI_LONG, 0, comm);
    c.frame_times.resize(size_t(frames));
    MPI_Bcast(c.frame_times.data(), int(frames), MPI_DOUBLE, 0, comm);
    return c;
}

}  // namespace

int distributed_run_command(const RunOptions& options, const MpiLaunch& launch, int* argc,
                            char*** argv) {
    std::optional<MpiProcesses> processes;
    if (!start_mpi_or_report(launch, argc, argv, processes)) return kExitFailure;
    const MPI_Comm comm = processes->comm();
    const int rank = processes->rank(), size = processes->size();
    std::string scene_text;
    std::optional<WorldDef> loaded;
    try {
        scene_text = read_scene_file(options.scene);
        loaded = parse_scene(scene_text, options.scene);
    } catch (const SceneError& e) {
        return bad_input(rank, e.what());
    }
    WorldDef& def = *loaded;
    if (options.duration) def.duration = *options.duration;
    const int threads = options.threads > 0 ? options.threads : omp_get_max_threads();
    std::optional<Simulation> world;
    std::optional<HaloExchange> exchange;
    try {
        // Each process makes only its share of the fluid (ExecutionOptions::parts).
        ExecutionOptions execution = command_execution_options(threads, options.simd);
        execution.part = processes->rank(), execution.parts = processes->size();
        // The machine's memory is shared by the processes that run on it.
        *execution.memory_budget_bytes /= double(processes->on_this_machine());
        world.emplace(def, execution);
        exchange.emplace(
            *processes, world->params().kernel.h,
            ExchangeOptions{def.parallel.rebalance_imbalance, def.parallel.rebalance_interval});
        world->set_exchange(&*exchange);
    } catch (const SceneError& e) {
        return bad_input(rank, e.what());
    }

    const std::string out =
        options.out_dir.empty() ? default_out_dir(options.scene) : options.out_dir;
    const std::string checkpoint_path = out + "/checkpoint.bin";
    const uint64_t fingerprint = scene_fingerprint(scene_text);
    std::optional<Checkpoint> resumed;
    if (options.resume) {
        resumed = read_shared_checkpoint(checkpoint_path, options.scene, fingerprint, def, *world,
                                         comm, rank);
        if (!resumed) return kExitBadInput;
        const bool own_piece = resumed->pieces == uint32_t(size);
        if (own_piece) {
            std::optional<std::string> state =
                own_piece_state(*resumed, checkpoint_path, fingerprint, *world, comm, rank, size);
            if (!state) return kExitBadInput;
            resumed->world = std::move(*state);
        }
        int restored = 1;
        std::string problem;
        try {
            // Before the first exchange: the whole world on every process, or its own piece.
            world->restore_state(resumed->world, own_piece);
        } catch (const std::runtime_error& e) {
            restored = 0, problem = e.what();
        }
        int all = 0;
        MPI_Allreduce(&restored, &all, 1, MPI_INT, MPI_MIN, comm);
        if (!all)
            return bad_input(rank, "--resume: " + checkpoint_path + ": cannot continue from it: " +
                                       (problem.empty() ? "another process could not" : problem));
    }
    const size_t kept = resumed ? resumed->frame_times.size() : 0;
    const bool per_process = def.parallel.output == ParallelDef::Output::PerProcess;
    int made = 1;
    if (rank == 0) {
        std::error_code ec;
        if (!options.resume) std::filesystem::create_directories(out, ec);
        made = !ec && std::filesystem::is_directory(out) ? 1 : 0;
        if (made) {
            remove_frame_files(out, "particles_", ".vtu", kept);
            remove_frame_files(out, "particles_", ".pvtu", kept);
            remove_frame_files(out, "bodies_", ".vtu", kept);
            if (!resumed) {
                std::filesystem::remove(checkpoint_path, ec);
                remove_frame_files(out, "checkpoint_p", ".bin");  // (checkpoint_piece_name)
            }
        }
    }
    MPI_Bcast(&made, 1, MPI_INT, 0, comm);
    if (!made) return bad_input(rank, "--out " + out + ": cannot create the output folder");
    // The renderer, on rank 0, which gathers each frame's fluid: as in a single run, a missing
    // ffmpeg or OpenGL fails before any simulation time.
    std::optional<OffscreenRecorder> recorder;
    int rendering = rank == 0 ? int(start_recorder_or_report(options, def, recorder)) : 1;
    MPI_Bcast(&rendering, 1, MPI_INT, 0, comm);
    if (!rendering) return kExitFailure;

    const long steps_before = world->stats().steps;
    install_interrupt_handler();
    // The signals any process has had (mpirun passes a Ctrl-C on to every process as
    // SIGTERM), agreed each step, so that all stop after the same step.
    int stop = 0;
    auto agree_on_stop = [&] {
        const int mine = interrupts();
        MPI_Allreduce(&mine, &stop, 1, MPI_INT, MPI_MAX, comm);
        return stop;
    };
    const auto wall_start = std::chrono::steady_clock::now();
    auto wall = [&] {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    };
    const double wall_before = resumed ? resumed->wall_seconds : 0.0;
    std::string status = "completed", message;
    int code = kExitOk;
    size_t frames = 0;
    try {
        // Rank 0's files, as a single run's (run_command.cpp).
        std::optional<PvdSeries> series, body_series;
        std::optional<CsvWriter> probes, loads, body_rows;
        const RigidBodies& bodies = world->bodies();
        std::vector<double> frame_times;
        if (rank == 0) {
            // The tank and its obstacles, for ParaView beside the particles.
            write_file_atomically(
                out + "/container.vtu",
                mesh_to_vtu(container_surface(def.container, def.obstacles), "part"));
            series.emplace(out, "particles", per_process ? ".pvtu" : ".vtu");
            if (resumed) {
                frame_times = resumed->frame_times;
                probes.emplace(out + "/probes.csv", resumed->probes_bytes);
                if (def.output.particles) series->continue_after(frame_times);
            } else {
                probes.emplace(out + "/probes.csv", probe_columns(def));
            }
            if (!bodies.empty()) {
                body_series.emplace(out, "bodies");
                if (resumed) {
                    body_rows.emplace(out + "/bodies.csv", resumed->bodies_bytes);
                    body_series->continue_after(frame_times);
                } else {
                    body_rows.emplace(out + "/bodies.csv", body_columns());
                }
            }
            if (def.output.loads) {
                if (resumed)
                    loads.emplace(out + "/loads.csv", resumed->loads_bytes);
                else
                    loads.emplace(out + "/loads.csv",
                                  std::vector<std::string>{"time", "fx", "fy", "fz"});
            }
        }
        LoadRows load_rows(world->time(), world->stats().container_impulse);
        Progress progress(rank == 0 ? Progress::detect(options.quiet) : Progress::Style::Quiet,
                          def.duration);
        // output.probe_fps: every step's values from the particles near the probes, gathered,
        // and rank 0's rows of their means (run_command.cpp).
        const bool probe_rows = def.output.probe_fps > 0.0;
        const std::vector<Aabb> reach = probe_reach(def, world->params());
        std::optional<ProbeMeans> probe_means;
        if (probe_rows) {
            if (rank == 0) {
                probe_means.emplace(def.output.probe_fps, probe_columns(def).size() - 1);
                if (resumed) probe_means->restore(resumed->probe_means);
            }
            world->set_step_start_observer([&] {
                const std::vector<double> values =
                    split_probe_values(*world, reach, comm, rank, size);
                if (probe_means) probe_means->add(world->time(), values, *probes);
            });
        }
        long particles = 0;  // over all processes, as of the last frame (for the progress line)
        auto write_frame = [&] {
            world->refresh();
            particles = sum_over(comm, long(world->owned_particles()));
            // The statistics a single run would have: the counts of every process summed.
            RunStatistics stats = world->stats();
            stats.particles_lost = sum_over(comm, stats.particles_lost);
            stats.wall_corrections = sum_over(comm, stats.wall_corrections);
            if (!bodies.empty()) check_bodies_agree(bodies, comm);
            const size_t frame = frames;  // this frame's number
            // The set of checkpoint pieces this frame writes: the other set stays whole.
            const uint32_t piece_set = uint32_t((frame + 1) % 2);
            GatheredFluid gathered;  // rank 0's whole fluid, where it is gathered
            std::vector<double> probe_values;
            if (per_process) {
                // Every process writes its pieces, and rank 0 lists them once all are written.
                uint32_t carried_made = 0;
                const std::vector<FrameParticle> mine = owned_frame_particles(*world, carried_made);
                if (def.output.particles)
                    write_file_atomically(out + "/" + frame_piece_name("particles", frame, rank),
                                          fluid_to_vtu(owned_fluid(*world, mine)));
                if (def.output.checkpoint)
                    write_file_atomically(
                        out + "/" + checkpoint_piece_name(uint32_t(rank), piece_set),
                        encode_checkpoint_piece({fingerprint, frame + 1, uint32_t(rank),
                                                 uint32_t(size),
                                                 piece_particles(mine, carried_made)}));
                if (!probe_rows) probe_values = split_probe_values(*world, reach, comm, rank, size);
                if (options.render) gathered = gather_fluid(*world, comm, rank, size);
                MPI_Barrier(comm);
            } else {
                gathered = gather_fluid(*world, comm, rank, size);
            }
            if (rank != 0) {
                ++frames;
                return;
            }
            const FluidState& all = gathered.fluid;
            if (!probe_rows && per_process) {
                probes->row(world->time(), probe_values);
            } else if (!probe_rows) {
                SortPlan plan;
                CellRanges cells;
                plan_cell_sort(world->grid(), all.x, all.y, all.z, plan, cells,
                               world->options().simd);  // (sorted already: the ranges)
                probes->row(world->time(), probe_row(def, world->time(),
                                                     read_probes(def, world->params(),
                                                                 world->grid(), cells, all)));
            }
            if (def.output.particles && per_process) {
                std::vector<std::string> pieces;
                for (int q = 0; q < size; ++q)
                    pieces.push_back(frame_piece_name("particles", frame, q));
                series->add_frame(world->time(), fluid_pieces_to_pvtu(pieces));
            } else if (def.output.particles) {
                series->add_frame(world->time(), fluid_to_vtu(all));
            }
            if (body_rows) {
                add_body_rows(*body_rows, world->time(), bodies);
                body_series->add_frame(world->time(), mesh_to_vtu(body_surfaces(bodies)));
            }
            if (loads) load_rows.add(*loads, world->time(), world->stats().container_impulse);
            if (recorder) recorder->record(*world, all);
            ++frames;
            // After the frame's files: the checkpoint never runs ahead of them.
            frame_times.push_back(world->time());
            if (!def.output.checkpoint) return;
            Checkpoint c = frame_checkpoint(fingerprint, frame_times, *probes,
                                            body_rows ? &*body_rows : nullptr,
                                            loads ? &*loads : nullptr, wall_before + wall());
            if (probe_means) c.probe_means = probe_means->save();
            if (per_process) {
                // The world without its particles: they are in the pieces just written.
                FluidState none;
                none.mass = world->fluid().mass;
                const Simulation& sim = *world;
                c.world = world->save_state(
                    none, std::vector<ParticleFloats>(sim.carried_arrays().size()), stats);
                c.pieces = uint32_t(size), c.piece_set = piece_set;
            } else {
                c.world = world->save_state(all, gathered.carried, stats);
            }
            write_file_atomically(checkpoint_path, encode_checkpoint(c));
        };
        if (resumed) {
            frames = resumed->frame_times.size();
            particles = sum_over(comm, long(world->owned_particles()));  // (restored, refreshed)
        } else {
            write_frame();
        }
        const double frame_dt = 1.0 / def.output.fps;
        try {
            while (world->time() < def.duration - kTimeEpsilon) {
                const double frame_end = std::min(def.duration, double(frames) * frame_dt);
                advance_to(*world, frame_end, [&] {
                    progress.update(world->time(), world->stats().steps, size_t(particles));
                    return agree_on_stop() < 2;  // a second Ctrl-C, or SIGTERM: stop now
                });
                write_frame();
                if (agree_on_stop() >= 1) break;  // a first Ctrl-C: this frame was the last
            }
        } catch (const SimulationError& e) {
            // Thrown on every process alike: the blow-up check reads the motion over all.
            status = "blew_up";
            message = e.what();
            code = kExitBlewUp;
        }
        // The last interval's row, at the time the run ended (not after a blow-up).
        if (probe_rows && code == kExitOk) {
            const std::vector<double> values = split_probe_values(*world, reach, comm, rank, size);
            if (probe_means) probe_means->finish(world->time(), values, *probes);
        }
        world->set_step_start_observer(nullptr);
        progress.finish(world->time(), world->stats().steps, size_t(particles));
        if (recorder) recorder->finish();
        if (code == kExitOk && stop > 0) {
            status = "interrupted";
            message = "stopped by a signal at t = " + std::to_string(world->time()) + " s";
            code = kExitInterrupted;
        }
        write_summary(out + "/summary.json", *world, *exchange, comm, rank, size, status, message,
                      wall_before + wall(), frames, threads);
    } catch (const std::runtime_error& e) {
        world->set_step_start_observer(nullptr);  // it refers to what the try block held
        // A write or a message that failed on this process: the others cannot go on.
        std::fprintf(stderr, "buoy: process %d: %s\n", rank, e.what());
        MPI_Abort(comm, kExitFailure);
        return kExitFailure;
    }
    if (rank == 0) {
        if (code == kExitBlewUp) std::fprintf(stderr, "buoy: error: %s\n", message.c_str());
        if (code == kExitInterrupted)
            std::fprintf(stderr, "buoy: interrupted: %s\n", message.c_str());
        if (!options.quiet || code != kExitOk)
            std::printf(
                "buoy: %s: %ld steps, %.3f s simulated in %.1f s on %d processes (%d "
                "threads each); %zu frames in %s\n",
                status.c_str(), world->stats().steps - steps_before, world->time(), wall(), size,
                threads, frames, out.c_str());
        if (recorder) report_rendering(options, *recorder, code);
    }
    return code;
}

#endif

}  // namespace buoy
