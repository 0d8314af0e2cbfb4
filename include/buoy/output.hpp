#pragma once
// Buoy's public API: a world's output files, as `buoy run` writes them (README, "Headless
// runs"): VTK XML frames ParaView opens, alone or as a time series, the probes' and bodies'
// CSV tables, and checkpoints. Each file is complete after each write: a frame or checkpoint
// is written to a temporary name and renamed, a table is flushed after each row.
#include <cstddef>
#include <memory>
#include <string>

#include "buoy/world.hpp"

namespace buoy {

// One frame of the fluid particles (.vtu, binary): points, point data velocity, density,
// pressure and id. Throws std::runtime_error when the file cannot be written.
void write_particles_vtu(const World& world, const std::string& path);
// The bodies' surfaces at their present poses (.vtu: triangles, point data velocity, cell
// data body).
void write_bodies_vtu(const World& world, const std::string& path);
// The container's walls (no lid on an open top) and the obstacles (.vtu: triangles, cell data
// part: 0 the tank, k the k-th obstacle).
void write_container_vtu(const World& world, const std::string& path);

// A time series ParaView opens as one: `folder`/`stem`_NNNNN.vtu, one per write, and
// `folder`/`stem`.pvd naming them with their times. `folder` must exist.
class FrameSeries {
  public:
    enum class Content { Particles, Bodies };
    FrameSeries(const std::string& folder, const std::string& stem = "particles",
                Content content = Content::Particles);
    ~FrameSeries();
    FrameSeries(FrameSeries&&) noexcept;
    FrameSeries& operator=(FrameSeries&&) noexcept;
    // The world now, at world.time().
    void write(const World& world);
    size_t frames() const;

  private:
    struct Series;
    std::unique_ptr<Series> series_;
    Content content_;
};

// probes.csv: time, one column per probe of the scene (and the tank's displacement in a
// shaken tank), one row per write.
class ProbeTable {
  public:
    ProbeTable(const std::string& path, const World& world);
    ~ProbeTable();
    ProbeTable(ProbeTable&&) noexcept;
    ProbeTable& operator=(ProbeTable&&) noexcept;
    // The probes now (refreshes the world, as World::probes).
    void write(World& world);

  private:
    struct Table;
    std::unique_ptr<Table> table_;
};

// bodies.csv: time, name, x, y, z, qw, qx, qy, qz, vx, vy, vz, wx, wy, wz; a row per body
// per write.
class BodyTable {
  public:
    explicit BodyTable(const std::string& path);
    ~BodyTable();
    BodyTable(BodyTable&&) noexcept;
    BodyTable& operator=(BodyTable&&) noexcept;
    void write(const World& world);

  private:
    struct Table;
    std::unique_ptr<Table> table_;
};

// A world's state in a file (World::save_state, in `buoy run`'s checkpoint format, with a
// checksum): read_checkpoint into a world built from the same scene, by the same build,
// continues the run. write_checkpoint refreshes the world first. read_checkpoint throws
// std::runtime_error naming the file when it is not such a checkpoint.
void write_checkpoint(World& world, const std::string& path);
void read_checkpoint(World& world, const std::string& path);

}  // namespace buoy
