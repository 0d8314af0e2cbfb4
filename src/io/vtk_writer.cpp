#include "io/vtk_writer.hpp"

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "io/atomic_file.hpp"

namespace buoy {
namespace {

// Accumulates appended-data blocks (UInt64 byte count, then the bytes) and their offsets.
class AppendedData {
  public:
    template <class T>
    size_t add(const T* data, size_t count) {
        const size_t offset = bytes_.size();
        const uint64_t n = uint64_t(count * sizeof(T));
        append(&n, sizeof n);
        append(data, size_t(n));
        return offset;
    }
    const std::string& bytes() const { return bytes_; }

  private:
    void append(const void* p, size_t n) {
        if (n) bytes_.append(static_cast<const char*>(p), n);
    }
    std::string bytes_;
};

std::string array_tag(const char* type, const char* name, int components, size_t offset) {
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "        <DataArray type=\"%s\" Name=\"%s\" NumberOfComponents=\"%d\" "
                  "format=\"appended\" offset=\"%zu\"/>\n",
                  type, name, components, offset);
    return buf;
}

const char* kVtuHeader =
    "<?xml version=\"1.0\"?>\n"
    "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
    "header_type=\"UInt64\">\n"
    "  <UnstructuredGrid>\n";

std::string piece_tag(size_t points, size_t cells) {
    return "    <Piece NumberOfPoints=\"" + std::to_string(points) + "\" NumberOfCells=\"" +
           std::to_string(cells) + "\">\n";
}

std::string vtu_footer(const AppendedData& data) {
    return "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n"
           "  <AppendedData encoding=\"raw\">\n   _" +
           data.bytes() + "\n  </AppendedData>\n</VTKFile>\n";
}

}  // namespace

std::string mesh_to_vtu(const TriangleMesh& mesh, const std::string& cell_label) {
    const size_t n = mesh.vertices.size(), cells = mesh.triangle_body.size();
    std::vector<float> xyz(3 * n), vel(3 * n);
    for (size_t i = 0; i < n; ++i)
        for (int a = 0; a < 3; ++a)
            xyz[3 * i + a] = mesh.vertices[i][a], vel[3 * i + a] = mesh.velocity[i][a];
    std::vector<int32_t> connectivity(mesh.triangles.begin(), mesh.triangles.end()), offsets(cells);
    std::vector<uint8_t> types(cells, 5);  // VTK_TRIANGLE
    for (size_t c = 0; c < cells; ++c) offsets[c] = int32_t(3 * (c + 1));
    AppendedData data;
    std::string xml = kVtuHeader + piece_tag(n, cells);
    xml += "      <PointData Vectors=\"velocity\">\n";
    xml += array_tag("Float32", "velocity", 3, data.add(vel.data(), vel.size()));
    xml += "      </PointData>\n      <CellData Scalars=\"" + cell_label + "\">\n";
    xml += array_tag("Int32", cell_label.c_str(), 1, data.add(mesh.triangle_body.data(), cells));
    xml += "      </CellData>\n      <Points>\n";
    xml += array_tag("Float32", "Points", 3, data.add(xyz.data(), xyz.size()));
    xml += "      </Points>\n      <Cells>\n";
    xml +=
        array_tag("Int32", "connectivity", 1, data.add(connectivity.data(), connectivity.size()));
    xml += array_tag("Int32", "offsets", 1, data.add(offsets.data(), cells));
    xml += array_tag("UInt8", "types", 1, data.add(types.data(), cells));
    return xml + vtu_footer(data);
}

std::string fluid_to_vtu(const FluidState& fluid) {
    const size_t n = fluid.size();
    std::vector<float> xyz(3 * n), vel(3 * n);
    for (size_t i = 0; i < n; ++i) {
        xyz[3 * i] = fluid.x[i], xyz[3 * i + 1] = fluid.y[i], xyz[3 * i + 2] = fluid.z[i];
        vel[3 * i] = fluid.vx[i], vel[3 * i + 1] = fluid.vy[i], vel[3 * i + 2] = fluid.vz[i];
    }
    std::vector<int32_t> connectivity(n), offsets(n);
    std::vector<uint8_t> types(n, 1);  // VTK_VERTEX
    for (size_t i = 0; i < n; ++i) connectivity[i] = int32_t(i), offsets[i] = int32_t(i + 1);

    AppendedData data;
    std::string xml = kVtuHeader + piece_tag(n, n);
    xml += "      <PointData Scalars=\"density\" Vectors=\"velocity\">\n";
    xml += array_tag("Float32", "velocity", 3, data.add(vel.data(), vel.size()));
    xml += array_tag("Float32", "density", 1, data.add(fluid.density.data(), n));
    xml += array_tag("Float32", "pressure", 1, data.add(fluid.pressure.data(), n));
    xml += array_tag("UInt32", "id", 1, data.add(fluid.id.data(), n));
    xml += "      </PointData>\n      <Points>\n";
    xml += array_tag("Float32", "Points", 3, data.add(xyz.data(), xyz.size()));
    xml += "      </Points>\n      <Cells>\n";
    xml += array_tag("Int32", "connectivity", 1, data.add(connectivity.data(), n));
    xml += array_tag("Int32", "offsets", 1, data.add(offsets.data(), n));
    xml += array_tag("UInt8", "types", 1, data.add(types.data(), n));
    return xml + vtu_footer(data);
}

std::string fluid_pieces_to_pvtu(const std::vector<std::string>& piece_files) {
    // The arrays as fluid_to_vtu writes them (VTK's XML formats, "Parallel File Formats").
    std::string xml =
        "<?xml version=\"1.0\"?>\n"
        "<VTKFile type=\"PUnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
        "header_type=\"UInt64\">\n"
        "  <PUnstructuredGrid GhostLevel=\"0\">\n"
        "    <PPointData Scalars=\"density\" Vectors=\"velocity\">\n"
        "      <PDataArray type=\"Float32\" Name=\"velocity\" NumberOfComponents=\"3\"/>\n"
        "      <PDataArray type=\"Float32\" Name=\"density\" NumberOfComponents=\"1\"/>\n"
        "      <PDataArray type=\"Float32\" Name=\"pressure\" NumberOfComponents=\"1\"/>\n"
        "      <PDataArray type=\"UInt32\" Name=\"id\" NumberOfComponents=\"1\"/>\n"
        "    </PPointData>\n"
        "    <PPoints>\n"
        "      <PDataArray type=\"Float32\" Name=\"Points\" NumberOfComponents=\"3\"/>\n"
        "    </PPoints>\n";
    for (const std::string& file : piece_files) xml += "    <Piece Source=\"" + file + "\"/>\n";
    return xml + "  </PUnstructuredGrid>\n</VTKFile>\n";
}

std::string frame_piece_name(const std::string& stem, size_t frame, int piece) {
    char name[96];
    std::snprintf(name, sizeof name, "%s_%05zu_p%d.vtu", stem.c_str(), frame, piece);
    return name;
}

PvdSeries::PvdSeries(std::string dir, std::string stem, std::string extension)
    : dir_(std::move(dir)), stem_(std::move(stem)), extension_(std::move(extension)) {}

std::string PvdSeries::frame_name(size_t frame, const std::string& extension) const {
    char name[64];
    std::snprintf(name, sizeof name, "%s_%05zu", stem_.c_str(), frame);
    return name + extension;
}

void PvdSeries::continue_after(const std::vector<double>& times) {
    entries_.clear();
    for (double t : times) {
        std::string name = frame_name(entries_.size(), extension_);
        std::error_code ec;
        if (!std::filesystem::exists(dir_ + "/" + name, ec))
            for (const char* other : {".vtu", ".pvtu"}) {
                const std::string candidate = frame_name(entries_.size(), other);
                if (std::filesystem::exists(dir_ + "/" + candidate, ec)) name = candidate;
            }
        entries_.emplace_back(t, name);
    }
}

void PvdSeries::add_frame(double time, const std::string& vtu_document) {
    const std::string name = frame_name(entries_.size(), extension_);
    write_file_atomically(dir_ + "/" + name, vtu_document);
    entries_.emplace_back(time, name);
    std::string pvd =
        "<?xml version=\"1.0\"?>\n"
        "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
        "  <Collection>\n";
    for (const auto& [t, file] : entries_) {
        char line[256];
        std::snprintf(line, sizeof line,
                      "    <DataSet timestep=\"%.9g\" group=\"\" part=\"0\" file=\"%s\"/>\n", t,
                      file.c_str());
        pvd += line;
    }
    pvd += "  </Collection>\n</VTKFile>\n";
    write_file_atomically(dir_ + "/" + stem_ + ".pvd", pvd);
}

}  // namespace buoy
