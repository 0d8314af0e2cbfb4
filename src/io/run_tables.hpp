#pragma once
// The columns and rows of a run's CSV tables (README, "Headless runs"): probes.csv and
// bodies.csv, the same for `buoy run` and the public writers (buoy/output.hpp).
#include <string>
#include <vector>

#include "bodies/rigid_bodies.hpp"
#include "io/csv_writer.hpp"
#include "sim/simulation.hpp"

namespace buoy {

// probes.csv: time, each probe's name, and in a shaken tank the tank's displacement (tank_dx,
// tank_dy, tank_dz: everything is written in the tank's frame; these columns place it).
std::vector<std::string> probe_columns(const WorldDef& def);
// The values after the time, for the world now (refreshes it).
std::vector<double> probe_row(Simulation& world);
// The same from the probes' values at `time` (read_probes, sim/probe_readings.hpp).
std::vector<double> probe_row(const WorldDef& def, double time, std::vector<double> values);

// bodies.csv: time, name, x, y, z, qw, qx, qy, qz, vx, vy, vz, wx, wy, wz.
std::vector<std::string> body_columns();
// A row per body at `time`: its name, pose and velocities.
void add_body_rows(CsvWriter& table, double time, const RigidBodies& bodies);

}  // namespace buoy
