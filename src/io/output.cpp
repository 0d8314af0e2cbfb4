// The public writers (buoy/output.hpp), over io's formats.
#include "buoy/output.hpp"

#include <stdexcept>

#include "bodies/body_surface.hpp"
#include "boundary/container_surface.hpp"
#include "io/atomic_file.hpp"
#include "io/checkpoint.hpp"
#include "io/csv_writer.hpp"
#include "io/run_tables.hpp"
#include "io/vtk_writer.hpp"
#include "sim/simulation.hpp"

namespace buoy {

void write_particles_vtu(const World& world, const std::string& path) {
    write_file_atomically(path, fluid_to_vtu(world.simulation().fluid()));
}

void write_bodies_vtu(const World& world, const std::string& path) {
    write_file_atomically(path, mesh_to_vtu(body_surfaces(world.simulation().bodies())));
}

void write_container_vtu(const World& world, const std::string& path) {
    const WorldDef& def = world.scene();
    write_file_atomically(path,
                          mesh_to_vtu(container_surface(def.container, def.obstacles), "part"));
}

struct FrameSeries::Series {
    PvdSeries pvd;
};

FrameSeries::FrameSeries(const std::string& folder, const std::string& stem, Content content)
    : series_(std::make_unique<Series>(Series{PvdSeries(folder, stem)})), content_(content) {}
FrameSeries::~FrameSeries() = default;
FrameSeries::FrameSeries(FrameSeries&&) noexcept = default;
FrameSeries& FrameSeries::operator=(FrameSeries&&) noexcept = default;

void FrameSeries::write(const World& world) {
    const Simulation& s = world.simulation();
    series_->pvd.add_frame(s.time(), content_ == Content::Particles
                                         ? fluid_to_vtu(s.fluid())
                                         : mesh_to_vtu(body_surfaces(s.bodies())));
}

size_t FrameSeries::frames() const {
    return series_->pvd.frames();
}

struct ProbeTable::Table {
    Table(const std::string& path, const std::vector<std::string>& columns) : csv(path, columns) {}
    CsvWriter csv;
};

ProbeTable::ProbeTable(const std::string& path, const World& world)
    : table_(std::make_unique<Table>(path, probe_columns(world.scene()))) {}
ProbeTable::~ProbeTable() = default;
ProbeTable::ProbeTable(ProbeTable&&) noexcept = default;
ProbeTable& ProbeTable::operator=(ProbeTable&&) noexcept = default;

void ProbeTable::write(World& world) {
    Simulation& s = world.simulation();
    table_->csv.row(s.time(), probe_row(s));
}

struct BodyTable::Table {
    Table(const std::string& path, const std::vector<std::string>& columns) : csv(path, columns) {}
    CsvWriter csv;
};

BodyTable::BodyTable(const std::string& path)
    : table_(std::make_unique<Table>(path, body_columns())) {}
BodyTable::~BodyTable() = default;
BodyTable::BodyTable(BodyTable&&) noexcept = default;
BodyTable& BodyTable::operator=(BodyTable&&) noexcept = default;

void BodyTable::write(const World& world) {
    add_body_rows(table_->csv, world.time(), world.simulation().bodies());
}

void write_checkpoint(World& world, const std::string& path) {
    world.refresh();  // the state is saved after a refresh, as a written frame's
    Checkpoint c;
    c.frame_times = {world.time()};
    c.world = world.save_state();
    write_file_atomically(path, encode_checkpoint(c));
}

void read_checkpoint(World& world, const std::string& path) {
    try {
        world.restore_state(read_whole_checkpoint_file(path).world);
    } catch (const std::runtime_error& e) {
        throw std::runtime_error(path + ": " + e.what());
    }
}

}  // namespace buoy
