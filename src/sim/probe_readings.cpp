#include "sim/probe_readings.hpp"

#include "sph/probes.hpp"

namespace buoy {

std::vector<double> read_probes(const WorldDef& def, const FluidParams& params,
                                const GridGeometry& grid, const CellRanges& cells,
                                const FluidState& fluid) {
    std::vector<double> values;
    for (const ProbeDef& p : def.probes) {
        if (p.type == ProbeType::Pressure && p.diameter > 0.0f)
            values.push_back(face_pressure(grid, cells, fluid, params.kernel, p.position, p.normal,
                                           p.diameter, params.spacing));
        else if (p.type == ProbeType::Pressure)
            values.push_back(interpolate_pressure(grid, cells, fluid, params.kernel, p.position.x,
                                                  p.position.y, p.position.z));
        else
            values.push_back(read_surface_height(def, params, grid, cells, fluid, p.position.x,
                                                 p.position.z, p.height_mode));
    }
    return values;
}

double read_surface_height(const WorldDef& def, const FluidParams& params, const GridGeometry& grid,
                           const CellRanges& cells, const FluidState& fluid, float x, float z,
                           HeightMode mode) {
    const Aabb& tank = def.container.box;
    const float top = def.container.open_top ? grid.upper().y : tank.max.y;
    if (mode == HeightMode::Highest)
        return surface_height(grid, cells, fluid, params.kernel, x, z, tank.min.y, top,
                              params.spacing);
    // The ground under the point: the floor, raised by the obstacles stacked on it there.
    float ground = tank.min.y;
    for (size_t pass = 0; pass < def.obstacles.size(); ++pass) {
        bool raised = false;
        for (const ObstacleDef& o : def.obstacles) {
            const bool under = x >= o.box.min.x && x <= o.box.max.x && z >= o.box.min.z &&
                               z <= o.box.max.z && o.box.min.y <= ground + params.spacing &&
                               o.box.max.y > ground;
            if (under) ground = o.box.max.y, raised = true;
        }
        if (!raised) break;
    }
    return column_height(grid, cells, fluid, params.kernel, x, z, tank.min.y, ground, top,
                         params.spacing);
}

}  // namespace buoy
