#include "io/run_tables.hpp"

#include "boundary/tank_motion.hpp"

namespace buoy {

std::vector<std::string> probe_columns(const WorldDef& def) {
    std::vector<std::string> columns{"time"};
    for (const auto& p : def.probes) columns.push_back(p.name);
    if (def.container.motion) columns.insert(columns.end(), {"tank_dx", "tank_dy", "tank_dz"});
    return columns;
}

std::vector<double> probe_row(Simulation& world) {
    return probe_row(world.def(), world.time(), world.probe_values());  // refreshes density
}

std::vector<double> probe_row(const WorldDef& def, double time, std::vector<double> values) {
    if (const std::optional<TankMotionDef>& tank = def.container.motion) {
        const glm::dvec3 d = tank_displacement(*tank, time);
        values.insert(values.end(), {d.x, d.y, d.z});
    }
    return values;
}

std::vector<std::string> body_columns() {
    return {"time", "name", "x",  "y",  "z",  "qw", "qx", "qy",
            "qz",   "vx",   "vy", "vz", "wx", "wy", "wz"};
}

void add_body_rows(CsvWriter& table, double time, const RigidBodies& bodies) {
    for (size_t k = 0; k < bodies.size(); ++k) {
        const BodyState& b = bodies.state(k);
        table.row(time, bodies.def(k).name,
                  {b.position.x, b.position.y, b.position.z, b.orientation.w, b.orientation.x,
                   b.orientation.y, b.orientation.z, b.velocity.x, b.velocity.y, b.velocity.z,
                   b.angular_velocity.x, b.angular_velocity.y, b.angular_velocity.z});
    }
}

}  // namespace buoy
