// The export of results.h5: its .xdmf (ParaView's XDMF reader) and VTK XML PolyData (.vtp + .pvd:
// ParaView, OVITO). Both are written under a .partial name and renamed when whole.
#include "Results.hpp"

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace mca::results {

namespace fs = std::filesystem;

namespace {

void commit(const std::string& partial, const std::string& path) {
    std::error_code ec;
    fs::rename(partial, path, ec);
    if (ec) throw ResultsError("cannot rename " + partial + " to " + path + ": " + ec.message());
}

std::string xmlEscape(const std::string& s) {
    std::string o;
    for (char c : s) {
        if (c == '&')
            o += "&amp;";
        else if (c == '<')
            o += "&lt;";
        else if (c == '>')
            o += "&gt;";
        else if (c == '"')
            o += "&quot;";
        else
            o += c;
    }
    return o;
}

// Base64 of bytes (RFC 4648), as VTK's binary inline format wants it.
void base64(const unsigned char* p, std::size_t n, std::string& out) {
    static const char* const k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::size_t i = 0;
    for (; i + 3 <= n; i += 3) {
        const unsigned v = (unsigned(p[i]) << 16) | (unsigned(p[i + 1]) << 8) | p[i + 2];
        out += k[v >> 18];
        out += k[(v >> 12) & 63];
        out += k[(v >> 6) & 63];
        out += k[v & 63];
    }
    if (i < n) {
        unsigned v = unsigned(p[i]) << 16;
        if (i + 1 < n) v |= unsigned(p[i + 1]) << 8;
        out += k[v >> 18];
        out += k[(v >> 12) & 63];
        out += i + 1 < n ? k[(v >> 6) & 63] : '=';
        out += '=';
    }
}

// One inline binary DataArray: a UInt64 byte count, then the values, base64-encoded as one
// stream (what vtkXMLWriter writes for uncompressed binary data).
template <class T>
void dataArray(std::string& out, const char* type, const std::string& name, int components,
               const std::vector<T>& v) {
    out += "        <DataArray type=\"";
    out += type;
    out += "\" Name=\"" + xmlEscape(name) + "\" NumberOfComponents=\"" +
           std::to_string(components) + "\" format=\"binary\">\n          ";
    const std::uint64_t bytes = v.size() * sizeof(T);
    std::vector<unsigned char> buf(sizeof bytes + bytes);
    std::memcpy(buf.data(), &bytes, sizeof bytes);
    if (bytes) std::memcpy(buf.data() + sizeof bytes, v.data(), bytes);
    base64(buf.data(), buf.size(), out);
    out += "\n        </DataArray>\n";
}

} // namespace

void writeXdmf(const std::string& resultsPath, const std::string& xdmfPath) {
    const ResultsReader r(resultsPath);
    const std::size_t n = r.automata();
    const std::size_t frames = r.frames();
    const std::vector<double> times = r.frameTimes();
    // The HDF5 path as seen from the .xdmf: beside it, by name.
    std::string h5 = fs::path(resultsPath).filename().string();
    if (fs::path(resultsPath).parent_path() != fs::path(xdmfPath).parent_path())
        h5 = fs::absolute(resultsPath).string();
    const std::string N = std::to_string(n), F = std::to_string(frames);
    std::ostringstream x;
    x.precision(17);
    x << "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
      << "<Xdmf Version=\"2.0\">\n <Domain>\n"
      << "  <Grid Name=\"automata\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    auto slab = [&](std::size_t k, const ResultsReader::FieldInfo& f, int component) {
        // Frame k's row of /particles/automata/<field>/value, or one component of it.
        const bool vec = f.components > 1;
        std::ostringstream s, countS, startS, allS;
        countS << "1 " << N;
        if (vec) countS << " " << (component >= 0 ? 1 : f.components);
        startS << k << " 0";
        if (vec) startS << " " << std::max(component, 0);
        allS << F << " " << N;
        if (vec) allS << " " << f.components;
        const std::string count = countS.str(), start = startS.str(), all = allS.str();
        const char* stride = vec ? "1 1 1" : "1 1";
        s << "      <DataItem ItemType=\"HyperSlab\" Dimensions=\"" << count
          << "\" Type=\"HyperSlab\">\n"
          << "       <DataItem Dimensions=\"3 " << (vec ? 3 : 2) << "\" Format=\"XML\">" << start
          << " " << stride << " " << count << "</DataItem>\n"
          << "       <DataItem Dimensions=\"" << all
          << "\" NumberType=\"Float\" Precision=\"4\" Format=\"HDF\">" << xmlEscape(h5)
          << ":/particles/automata/" << f.name << "/value</DataItem>\n      </DataItem>\n";
        return s.str();
    };
    const ResultsReader::FieldInfo* pos = r.field("position");
    if (!pos) throw ResultsError(resultsPath + ": no position field");
    for (std::size_t k = 0; k < frames; ++k) {
        x << "   <Grid Name=\"frame_" << k << "\" GridType=\"Uniform\">\n"
          << "    <Time Value=\"" << times[k] << "\" />\n"
          << "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << N
          << "\" NodesPerElement=\"1\">\n"
          << "     <DataItem Dimensions=\"" << N << "\" NumberType=\"Int\" Precision=\"4\""
          << " Format=\"HDF\">" << xmlEscape(h5) << ":/particles/automata/id</DataItem>\n"
          << "    </Topology>\n"
          << "    <Geometry GeometryType=\"XY\">\n"
          << slab(k, *pos, -1) << "    </Geometry>\n";
        for (const auto& f : r.fields()) {
            if (f.name == "position") continue;
            if (f.components == 1) {
                x << "    <Attribute Name=\"" << f.name
                  << "\" AttributeType=\"Scalar\" Center=\"Node\">\n"
                  << slab(k, f, -1) << "    </Attribute>\n";
            } else {
                static const char* const kAxis[] = {"_x", "_y", "_z"};
                for (int c = 0; c < f.components && c < 3; ++c)
                    x << "    <Attribute Name=\"" << f.name << kAxis[c]
                      << "\" AttributeType=\"Scalar\" Center=\"Node\">\n"
                      << slab(k, f, c) << "    </Attribute>\n";
            }
        }
        for (const char* s : {"body", "radius"})
            x << "    <Attribute Name=\"" << s << "\" AttributeType=\"Scalar\" Center=\"Node\">\n"
              << "     <DataItem Dimensions=\"" << N << "\" NumberType=\""
              << (std::strcmp(s, "body") == 0 ? "Int\" Precision=\"4" : "Float\" Precision=\"8")
              << "\" Format=\"HDF\">" << xmlEscape(h5) << ":/particles/automata/" << s
              << "</DataItem>\n    </Attribute>\n";
        x << "   </Grid>\n";
    }
    x << "  </Grid>\n </Domain>\n</Xdmf>\n";
    const std::string partial = xdmfPath + ".partial";
    {
        std::ofstream o(partial);
        o << x.str();
        if (!o) throw ResultsError("cannot write " + partial);
    }
    commit(partial, xdmfPath);
}

std::size_t exportVtp(const std::string& resultsPath, const std::string& outDir) {
    const ResultsReader r(resultsPath);
    std::error_code ec;
    fs::create_directories(outDir, ec);
    if (ec) throw ResultsError("cannot create " + outDir + ": " + ec.message());
    const std::string pvd = (fs::path(outDir) / "results.pvd").string();
    if (fs::exists(pvd, ec))
        throw ResultsError(outDir + " already holds an export (results.pvd); choose another "
                                    "directory or remove it");
    const std::size_t n = r.automata();
    const std::size_t frames = r.frames();
    const std::vector<double> times = r.frameTimes();
    std::vector<std::int32_t> body = r.body();
    std::vector<double> radius = r.radius();
    std::vector<std::int32_t> id(n);
    std::vector<std::int64_t> conn(n), offsets(n);
    for (std::size_t k = 0; k < n; ++k) {
        id[k] = static_cast<std::int32_t>(k);
        conn[k] = static_cast<std::int64_t>(k);
        offsets[k] = static_cast<std::int64_t>(k + 1);
    }
    std::ostringstream list;
    list.precision(17);
    for (std::size_t k = 0; k < frames; ++k) {
        char name[32];
        std::snprintf(name, sizeof name, "frame_%05zu.vtp", k);
        std::string out;
        out.reserve(n * 64);
        out += "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" "
               "byte_order=\"LittleEndian\" header_type=\"UInt64\">\n  <PolyData>\n";
        out += "    <Piece NumberOfPoints=\"" + std::to_string(n) + "\" NumberOfVerts=\"" +
               std::to_string(n) +
               "\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n";
        out += "      <PointData Scalars=\"pressure\">\n";
        for (const auto& f : r.fields()) {
            if (f.name == "position") continue;
            std::vector<float> v = r.read(f.name, k);
            if (f.components == 2) { // as 3-vectors, which every VTK filter takes
                std::vector<float> v3(3 * n, 0.0f);
                for (std::size_t a = 0; a < n; ++a) {
                    v3[3 * a] = v[2 * a];
                    v3[3 * a + 1] = v[2 * a + 1];
                }
                dataArray(out, "Float32", f.name, 3, v3);
            } else {
                dataArray(out, "Float32", f.name, f.components, v);
            }
        }
        dataArray(out, "Int32", "id", 1, id);
        dataArray(out, "Int32", "body", 1, body);
        dataArray(out, "Float64", "radius", 1, radius);
        out += "      </PointData>\n      <Points>\n";
        {
            const std::vector<float> p = r.read("position", k);
            std::vector<float> p3(3 * n, 0.0f);
            for (std::size_t a = 0; a < n; ++a) {
                p3[3 * a] = p[2 * a];
                p3[3 * a + 1] = p[2 * a + 1];
            }
            dataArray(out, "Float32", "Points", 3, p3);
        }
        out += "      </Points>\n      <Verts>\n";
        dataArray(out, "Int64", "connectivity", 1, conn);
        dataArray(out, "Int64", "offsets", 1, offsets);
        out += "      </Verts>\n    </Piece>\n  </PolyData>\n</VTKFile>\n";
        const std::string path = (fs::path(outDir) / name).string();
        {
            std::ofstream o(path + ".partial", std::ios::binary);
            o << out;
            if (!o) throw ResultsError("cannot write " + path + ".partial");
        }
        commit(path + ".partial", path);
        list << "    <DataSet timestep=\"" << times[k] << "\" part=\"0\" file=\"" << name
             << "\"/>\n";
    }
    {
        std::ofstream o(pvd + ".partial");
        o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" "
             "byte_order=\"LittleEndian\">\n  <Collection>\n"
          << list.str() << "  </Collection>\n</VTKFile>\n";
        if (!o) throw ResultsError("cannot write " + pvd + ".partial");
    }
    commit(pvd + ".partial", pvd);
    return frames;
}

} // namespace mca::results
