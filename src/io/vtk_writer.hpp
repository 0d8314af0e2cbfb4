#pragma once
// VTK XML output that ParaView opens: one UnstructuredGrid (.vtu, raw appended binary) per
// frame with one vertex cell per particle, and a .pvd collection naming them with times.
#include <string>
#include <vector>

#include "bodies/body_surface.hpp"
#include "sph/fluid_state.hpp"

namespace buoy {

// The .vtu document for the fluid particles: points, point data velocity, density, pressure
// and id.
std::string fluid_to_vtu(const FluidState& fluid);

// The .vtu document for surfaces: triangles with point data velocity and cell data
// `cell_label` (the mesh's triangle_body: a body's index, or a part of the container).
std::string mesh_to_vtu(const TriangleMesh& mesh, const std::string& cell_label = "body");

// The parallel .pvtu document (ParaView's PUnstructuredGrid) that lists the pieces of one
// fluid frame, each a fluid_to_vtu document in a file named as given (relative to the
// .pvtu's folder).
std::string fluid_pieces_to_pvtu(const std::vector<std::string>& piece_files);

// `<stem>_NNNNN_pK.vtu`: piece K of frame NNNNN of a series (fluid_pieces_to_pvtu).
std::string frame_piece_name(const std::string& stem, size_t frame, int piece);

class PvdSeries {
  public:
    // `dir` must exist; files are named `<dir>/<stem>_NNNNN<extension>` (".vtu", or ".pvtu"
    // for frames in pieces) and `<dir>/<stem>.pvd`.
    PvdSeries(std::string dir, std::string stem, std::string extension = ".vtu");

    // Writes the frame file, then rewrites the collection (both atomically).
    void add_frame(double time, const std::string& vtu_document);
    size_t frames() const { return entries_.size(); }
    // Continues a series whose first frames (at these times) an earlier run wrote: the next
    // add_frame is frame number times.size(), and the collection lists them all (each by
    // the file the folder holds for it: of this series' extension, else .vtu or .pvtu, as
    // when a run resumed split writes its frames in pieces).
    void continue_after(const std::vector<double>& times);

  private:
    std::string frame_name(size_t frame, const std::string& extension) const;
    std::string dir_, stem_, extension_;
    std::vector<std::pair<double, std::string>> entries_;
};

}  // namespace buoy
