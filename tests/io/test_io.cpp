#include <catch2/catch.hpp>

#include "support/test_support.hpp"

#include <remesh/error.hpp>
#include <remesh/mesh_io.hpp>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <random>
#include <sstream>
#include <unistd.h>

using namespace remesh;
namespace fs = std::filesystem;

namespace {

/// A fresh directory under the system temp dir, removed at scope exit.
class TempDir {
public:
    TempDir() {
        std::random_device rd;
        for (;;) {
            m_path = fs::temp_directory_path() / ("remesh_io_test_" + std::to_string(rd()));
            if (fs::create_directory(m_path)) break;
        }
    }
    ~TempDir() {
        std::error_code ec;
        fs::remove_all(m_path, ec);
    }
    std::string file(const std::string& name) const { return (m_path / name).string(); }
    /// Names of the entries in the directory, sorted.
    std::vector<std::string> entries() const {
        std::vector<std::string> out;
        for (const auto& e : fs::directory_iterator(m_path)) out.push_back(e.path().filename().string());
        std::sort(out.begin(), out.end());
        return out;
    }

private:
    fs::path m_path;
};

void write_text(const std::string& path, const std::string& text) {
    std::ofstream out(path, std::ios::binary);
    out << text;
}

std::string read_text(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

/// Runs f, which must throw IoError; returns it.
IoError io_error(const std::function<void()>& f) {
    try {
        f();
    } catch (const IoError& e) {
        return e;
    } catch (const std::exception& e) {
        FAIL("expected IoError, got " << e.what());
    }
    FAIL("expected IoError, nothing thrown");
    return IoError("", 0, "");
}

/// f must throw an IoError naming `file` at `line`, mentioning `fragment`.
void check_error(const std::function<void()>& f, const std::string& file, long line, const std::string& fragment = "") {
    const IoError e = io_error(f);
    INFO(e.what());
    CHECK(std::string(e.what()).find(file) != std::string::npos);
    CHECK(e.line() == line);
    CHECK(std::string(e.what()).find('\n') == std::string::npos);
    if (!fragment.empty()) CHECK(std::string(e.what()).find(fragment) != std::string::npos);
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

std::vector<int> normalized(const std::vector<int>& v, std::size_t n) { return v.empty() ? std::vector<int>(n, 0) : v; }

/// Exact equality; an empty label/marker array equals an all-zero one.
void check_same(const MeshData& a, const MeshData& b, bool faces = true) {
    REQUIRE(a.points.size() == b.points.size());
    std::size_t bad_points = 0;
    for (std::size_t i = 0; i < a.points.size(); ++i)
        for (int c = 0; c < 3; ++c) bad_points += !same_bits(a.points[i][c], b.points[i][c]);
    CHECK(bad_points == 0);
    CHECK(a.tets == b.tets);
    CHECK(normalized(a.tet_labels, a.tets.size()) == normalized(b.tet_labels, b.tets.size()));
    CHECK(normalized(a.point_markers, a.points.size()) == normalized(b.point_markers, b.points.size()));
    if (!faces) return;
    REQUIRE(a.faces.size() == b.faces.size());
    for (std::size_t i = 0; i < a.faces.size(); ++i) {
        CHECK(a.faces[i].v == b.faces[i].v);
        CHECK(a.faces[i].marker == b.faces[i].marker);
    }
}

/// kuhn_cube(n) with awkward coordinates, labels, point markers and faces.
MeshData decorated_cube(int n) {
    MeshData d = test::kuhn_cube(n);
    std::mt19937_64 rng(42);
    std::uniform_real_distribution<double> jitter(-1e-3, 1e-3);
    for (auto& p : d.points)
        for (int c = 0; c < 3; ++c)
            if (p[c] != 0.0 && p[c] != 1.0) p[c] += jitter(rng) / 3.0;
    d.points[0].x() = -0.0;
    d.points[1].y() = 1e-300;  // deep underflow territory still round-trips
    d.points[2].z() = 1.0 / 3.0;
    for (std::size_t t = 0; t < d.tets.size(); ++t) d.tet_labels.push_back(static_cast<int>(t % 3) - 1);
    for (std::size_t v = 0; v < d.points.size(); ++v) d.point_markers.push_back(static_cast<int>(v % 5));
    for (std::size_t t = 0; t < d.tets.size(); t += 7) {
        const auto& tv = d.tets[t];
        d.faces.push_back({{tv[0], tv[2], tv[1]}, static_cast<int>(t) + 1});
    }
    return d;
}

long ele_header_count(const std::string& path) {
    std::ifstream in(path);
    long n = -1;
    in >> n;
    return n;
}

const char* const kFormats[] = {"base", "out.node", "out.ele", "out.mesh", "out.vtu", "out.vtk"};

std::string format_path(const TempDir& dir, const std::string& f) { return dir.file(f == "base" ? "out" : f); }

}  // namespace

// ---------------------------------------------------------------------------
// round trips

TEST_CASE("every format round-trips cube1k exactly", "[io]") {
    const MeshData original = read_mesh(test::data_path("cube1k.node"));
    REQUIRE(original.tets.size() == 1350);
    REQUIRE(original.points.size() == 388);
    TempDir dir;
    for (const std::string f : kFormats) {
        SECTION(f) {
            const std::string path = format_path(dir, f);
            write_mesh(path, original);
            check_same(original, read_mesh(path));
        }
    }
}

TEST_CASE("every format round-trips a decorated Kuhn cube exactly", "[io]") {
    const MeshData original = decorated_cube(2);
    TempDir dir;
    for (const std::string f : kFormats) {
        SECTION(f) {
            const std::string path = format_path(dir, f);
            write_mesh(path, original);
            check_same(original, read_mesh(path));
        }
    }
    SECTION("plain kuhn_cube(2) without labels or faces") {
        const MeshData plain = test::kuhn_cube(2);
        for (const std::string f : kFormats) {
            const std::string path = format_path(dir, f);
            write_mesh(path, plain);
            const MeshData back = read_mesh(path);
            check_same(plain, back);
            CHECK(back.faces.empty());
        }
    }
}

TEST_CASE("TetGen base and file names are interchangeable", "[io]") {
    const MeshData original = decorated_cube(1);
    TempDir dir;
    write_mesh(dir.file("m"), original);
    CHECK(dir.entries() == std::vector<std::string>{"m.ele", "m.face", "m.node"});
    check_same(original, read_mesh(dir.file("m")));
    check_same(original, read_mesh(dir.file("m.ele")));
    check_same(original, read_mesh(dir.file("m.face")));
    // A base name with an unknown extension is still found through base.node.
    write_mesh(dir.file("run.1.node"), original);
    check_same(original, read_mesh(dir.file("run.1")));
}

TEST_CASE("TetGen output is 0-based with full precision", "[io]") {
    MeshData d = test::kuhn_cube(1);
    d.points[1].x() = 0.1;
    TempDir dir;
    write_mesh(dir.file("m"), d);
    std::istringstream node(read_text(dir.file("m.node")));
    std::string line;
    std::getline(node, line);
    CHECK(line == "8 3 0 0");
    std::getline(node, line);
    CHECK(line == "0 0 0 0");
    std::getline(node, line);
    CHECK(line == "1 0.10000000000000001 0 0");
    std::istringstream ele(read_text(dir.file("m.ele")));
    std::getline(ele, line);
    CHECK(line == "6 4 0");
    std::getline(ele, line);
    CHECK(line.rfind("0 ", 0) == 0);
    CHECK_FALSE(fs::exists(dir.file("m.face")));
}

TEST_CASE("write_vtu stores extra cell and point arrays", "[io]") {
    const MeshData d = decorated_cube(1);
    TempDir dir;
    const std::string path = dir.file("fields.vtu");
    std::vector<double> per_tet(d.tets.size() * 3), per_point(d.points.size());
    for (std::size_t i = 0; i < per_tet.size(); ++i) per_tet[i] = 0.5 * i;
    for (std::size_t i = 0; i < per_point.size(); ++i) per_point[i] = std::sqrt(double(i));
    write_vtu(path, d, {{"velocity", 3, per_tet}}, {{"pressure", 1, per_point}});
    check_same(d, read_mesh(path));
    const std::string text = read_text(path);
    CHECK(text.find("Name=\"velocity\"") != std::string::npos);
    CHECK(text.find("Name=\"pressure\"") != std::string::npos);
    CHECK(text.find("appended") != std::string::npos);

    SECTION("a cell array may also cover the face cells") {
        const std::string all = dir.file("all.vtu");
        write_vtu(all, d, {{"c", 1, std::vector<double>(d.tets.size() + d.faces.size(), 1.0)}}, {});
        check_same(d, read_mesh(all));
    }
    SECTION("wrong array size is an error and writes nothing") {
        const std::string bad = dir.file("bad.vtu");
        check_error([&] { write_vtu(bad, d, {{"x", 1, {1.0, 2.0}}}, {}); }, "bad.vtu", 0, "'x'");
        check_error([&] { write_vtu(bad, d, {}, {{"p", 2, per_point}}); }, "bad.vtu", 0, "'p'");
        CHECK_FALSE(fs::exists(bad));
    }
}

TEST_CASE("a stale TetGen .face file is replaced", "[io]") {
    TempDir dir;
    write_mesh(dir.file("m"), decorated_cube(1));
    REQUIRE(fs::exists(dir.file("m.face")));
    write_mesh(dir.file("m"), test::kuhn_cube(1));
    CHECK(read_mesh(dir.file("m")).faces.empty());
}

// ---------------------------------------------------------------------------
// TetGen input variants

TEST_CASE("TetGen: 1-based indices, attributes, markers, comments, .face", "[io]") {
    TempDir dir;
    write_text(dir.file("t.node"),
               "# a comment line\n"
               "5  3  2  1   # header comment\n"
               "1  0.0 0.0 0.0   7.5 8.5   11\n"
               "2  1.0 0.0 0.0   0   0     12\n"
               "\n"
               "3  0.0 1.0 0.0   0   0     13\r\n"
               "5  1.0 1.0 1.0   0   0     15\n"  // out of order is fine
               "4  0.0 0.0 1.0   0   0     14\n");
    write_text(dir.file("t.ele"),
               "2 4 2\n"
               "1  1 2 3 4   3 0.25\n"
               "2  2 3 4 5   -2 0\n");
    write_text(dir.file("t.face"),
               "2 1\n"
               "1  1 2 3  21\n"
               "2  2 3 5  22  1 -1\n");  // extra columns (tetgen -nn) tolerated
    const MeshData d = read_mesh(dir.file("t.node"));
    REQUIRE(d.points.size() == 5);
    CHECK(d.points[0] == Vec3(0, 0, 0));
    CHECK(d.points[3] == Vec3(0, 0, 1));
    CHECK(d.points[4] == Vec3(1, 1, 1));
    CHECK(d.point_markers == std::vector<int>{11, 12, 13, 14, 15});
    REQUIRE(d.tets.size() == 2);
    CHECK(d.tets[0] == TetVertices{0, 1, 2, 3});
    CHECK(d.tets[1] == TetVertices{1, 2, 3, 4});
    CHECK(d.tet_labels == std::vector<int>{3, -2});
    REQUIRE(d.faces.size() == 2);
    CHECK(d.faces[1].v == std::array<VertexId, 3>{1, 2, 4});
    CHECK(d.faces[1].marker == 22);
}

TEST_CASE("TetGen: 10-node tets keep the corners, short headers default", "[io]") {
    TempDir dir;
    write_text(dir.file("q.node"), "4\n0 0 0 0\n1 1 0 0\n2 0 1 0\n3 0 0 1\n");
    write_text(dir.file("q.ele"), "1 10\n0 0 1 2 3 0 1 2 3 0 1\n");
    const MeshData d = read_mesh(dir.file("q"));
    REQUIRE(d.tets.size() == 1);
    CHECK(d.tets[0] == TetVertices{0, 1, 2, 3});
    CHECK(d.tet_labels.empty());
    CHECK(d.point_markers.empty());
}

// ---------------------------------------------------------------------------
// Medit input variants

TEST_CASE("Medit: extra keyword blocks are skipped", "[io]") {
    TempDir dir;
    write_text(dir.file("m.mesh"),
               "MeshVersionFormatted 1\n"
               "# comment\n"
               "Dimension\n3\n"
               "Vertices\n5\n"
               "0 0 0 1\n1 0 0 2\n0 1 0 3\n0 0 1 4\n1 1 1 5\n"
               "Edges\n2\n1 2 0\n2 3 0\n"
               "Corners\n2\n1 2\n"
               "Ridges 1 1\n"
               "RequiredVertices\n1\n5\n"
               "Normals\n1\n0 0 1\n"
               "NormalAtVertices\n1\n1 1\n"
               "SomeFutureKeyword\n2\n1 2 3 4 5 6\n7 8\n"
               "Triangles\n1\n1 2 3 9\n"
               "Tetrahedra\n2\n1 2 3 4 6\n2 3 4 5 7\n"
               "Quadrilaterals\n1\n1 2 3 4 0\n"
               "End\n"
               "anything after End is ignored\n");
    const MeshData d = read_mesh(dir.file("m.mesh"));
    REQUIRE(d.points.size() == 5);
    CHECK(d.point_markers == std::vector<int>{1, 2, 3, 4, 5});
    REQUIRE(d.tets.size() == 2);
    CHECK(d.tets[1] == TetVertices{1, 2, 3, 4});
    CHECK(d.tet_labels == std::vector<int>{6, 7});
    REQUIRE(d.faces.size() == 1);
    CHECK(d.faces[0].v == std::array<VertexId, 3>{0, 1, 2});
    CHECK(d.faces[0].marker == 9);
}

// ---------------------------------------------------------------------------
// VTK input variants

namespace {

std::string vtu_text(const std::string& points, const std::string& conn, const std::string& offsets,
                     const std::string& types, int npoints, int ncells, const std::string& cell_data = "",
                     const std::string& point_type = "Float64") {
    return "<?xml version=\"1.0\"?>\n"
           "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
           "<UnstructuredGrid>\n<Piece NumberOfPoints=\"" +
           std::to_string(npoints) + "\" NumberOfCells=\"" + std::to_string(ncells) +
           "\">\n"
           "<Points><DataArray type=\"" +
           point_type + "\" NumberOfComponents=\"3\" format=\"ascii\">" + points +
           "</DataArray></Points>\n"
           "<Cells>\n"
           "<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">" +
           conn +
           "</DataArray>\n"
           "<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">" +
           offsets +
           "</DataArray>\n"
           "<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">" +
           types +
           "</DataArray>\n"
           "</Cells>\n" +
           cell_data + "</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
}

const char* const kFivePoints = "0 0 0 1 0 0 0 1 0 0 0 1 1 1 1";

}  // namespace

TEST_CASE("VTU: region labels, boundary_marker triangles, Float32 points", "[io]") {
    TempDir dir;
    const std::string cd =
        "<CellData>\n"
        "<DataArray type=\"Int32\" Name=\"region\" format=\"ascii\">4 5 0</DataArray>\n"
        "<DataArray type=\"Int32\" Name=\"boundary_marker\" format=\"ascii\">0 0 8</DataArray>\n"
        "</CellData>\n";
    write_text(dir.file("a.vtu"),
               vtu_text(kFivePoints, "0 1 2 3 1 2 3 4 0 1 2", "4 8 11", "10 10 5", 5, 3, cd, "Float32"));
    const MeshData d = read_mesh(dir.file("a.vtu"));
    REQUIRE(d.points.size() == 5);
    CHECK(d.points[4] == Vec3(1, 1, 1));
    REQUIRE(d.tets.size() == 2);
    CHECK(d.tets[1] == TetVertices{1, 2, 3, 4});
    CHECK(d.tet_labels == std::vector<int>{4, 5});
    REQUIRE(d.faces.size() == 1);
    CHECK(d.faces[0].marker == 8);
}

TEST_CASE("VTU: bad cells are reported", "[io]") {
    TempDir dir;
    SECTION("hexahedron") {
        write_text(dir.file("h.vtu"),
                   vtu_text("0 0 0 1 0 0 1 1 0 0 1 0 0 0 1 1 0 1 1 1 1 0 1 1", "0 1 2 3 4 5 6 7", "8", "12", 8, 1));
        check_error([&] { read_mesh(dir.file("h.vtu")); }, "h.vtu", 0, "unsupported cell type 12 (hexahedron)");
    }
    SECTION("point id out of range") {
        write_text(dir.file("r.vtu"), vtu_text(kFivePoints, "0 1 2 9", "4", "10", 5, 1));
        check_error([&] { read_mesh(dir.file("r.vtu")); }, "r.vtu", 0, "out of range");
    }
    SECTION("repeated vertex") {
        write_text(dir.file("d.vtu"), vtu_text(kFivePoints, "0 1 2 1", "4", "10", 5, 1));
        check_error([&] { read_mesh(dir.file("d.vtu")); }, "d.vtu", 0, "repeated");
    }
    SECTION("no tetrahedra") {
        write_text(dir.file("n.vtu"), vtu_text(kFivePoints, "0 1 2", "3", "5", 5, 1));
        check_error([&] { read_mesh(dir.file("n.vtu")); }, "n.vtu", 0, "no tetrahedra");
    }
    SECTION("triangles without a marker array are checked, then dropped") {
        write_text(dir.file("t.vtu"), vtu_text(kFivePoints, "0 1 2 3 0 1 2", "4 7", "10 5", 5, 2));
        const MeshData d = read_mesh(dir.file("t.vtu"));
        CHECK(d.tets.size() == 1);
        CHECK(d.faces.empty());
        write_text(dir.file("t.vtu"), vtu_text(kFivePoints, "0 1 2 3 0 1 7", "4 7", "10 5", 5, 2));
        check_error([&] { read_mesh(dir.file("t.vtu")); }, "t.vtu", 0, "cell 1: point id 7");
    }
}

TEST_CASE("VTU: unreadable files", "[io]") {
    TempDir dir;
    SECTION("garbage") {
        write_text(dir.file("g.vtu"), "this is not xml at all\n");
        check_error([&] { read_mesh(dir.file("g.vtu")); }, "g.vtu", 0);
    }
    SECTION("empty") {
        write_text(dir.file("e.vtu"), "");
        check_error([&] { read_mesh(dir.file("e.vtu")); }, "e.vtu", 0);
    }
    SECTION("truncated binary") {
        write_mesh(dir.file("t.vtu"), decorated_cube(2));
        const std::string full = read_text(dir.file("t.vtu"));
        for (const double fraction : {0.2, 0.5, 0.9, 0.99}) {
            write_text(dir.file("t.vtu"), full.substr(0, static_cast<std::size_t>(fraction * full.size())));
            check_error([&] { read_mesh(dir.file("t.vtu")); }, "t.vtu", 0);
        }
    }
    SECTION("polydata instead of an unstructured grid") {
        write_text(dir.file("p.vtu"),
                   "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\">\n<PolyData>\n"
                   "<Piece NumberOfPoints=\"0\" NumberOfPolys=\"0\"></Piece></PolyData></VTKFile>\n");
        check_error([&] { read_mesh(dir.file("p.vtu")); }, "p.vtu", 0);
    }
}

TEST_CASE("legacy VTK: ASCII variants written by other tools", "[io]") {
    TempDir dir;
    SECTION("version 5.1 offsets/connectivity with field data and metadata") {
        write_text(dir.file("v5.vtk"),
                   "# vtk DataFile Version 5.1\n"
                   "vtk output\n"
                   "ASCII\n"
                   "DATASET UNSTRUCTURED_GRID\n"
                   "FIELD FieldData 1\n"
                   "TIME 1 1 double\n"
                   "0.5\n"
                   "POINTS 5 float\n"
                   "0 0 0 1 0 0 0 1 0\n0 0 1 1 1 1\n"
                   "CELLS 4 11\n"
                   "OFFSETS vtktypeint64\n0 4 8 11\n"
                   "CONNECTIVITY vtktypeint64\n0 1 2 3\n1 2 3 4\n0 1 2\n"
                   "CELL_TYPES 3\n10\n10\n5\n"
                   "CELL_DATA 3\n"
                   "FIELD FieldData 2\n"
                   "label 1 3 int\n2 3 0\n"
                   "METADATA\nINFORMATION 0\n\n"
                   "junk 2 3 double\n1 2 3 4 5 6\n"
                   "SCALARS marker int 1\nLOOKUP_TABLE default\n0 0 6\n"
                   "VECTORS v double\n0 0 0 0 0 0 0 0 0\n"
                   "POINT_DATA 5\n"
                   "SCALARS point_marker int\nLOOKUP_TABLE default\n1 2 3 4 5\n"
                   "NORMALS n float\n0 0 1 0 0 1 0 0 1 0 0 1 0 0 1\n");
        const MeshData d = read_mesh(dir.file("v5.vtk"));
        REQUIRE(d.tets.size() == 2);
        CHECK(d.tets[1] == TetVertices{1, 2, 3, 4});
        CHECK(d.tet_labels == std::vector<int>{2, 3});
        REQUIRE(d.faces.size() == 1);
        CHECK(d.faces[0].marker == 6);
        CHECK(d.point_markers == std::vector<int>{1, 2, 3, 4, 5});
    }
}

namespace {

template <class T>
std::string big_endian(T value) {
    unsigned char bytes[sizeof(T)];
    std::memcpy(bytes, &value, sizeof(T));
    std::string out(sizeof(T), '\0');
    for (std::size_t i = 0; i < sizeof(T); ++i) out[i] = static_cast<char>(bytes[sizeof(T) - 1 - i]);
    return out;
}

template <class T>
std::string big_endian_all(std::initializer_list<T> values) {
    std::string out;
    for (const T v : values) out += big_endian(v);
    return out;
}

/// Five points, tets (0 1 2 3), (1 2 3 4) and triangle (0 1 2) in binary legacy VTK.
std::string binary_vtk(bool version5) {
    std::string s = std::string("# vtk DataFile Version ") + (version5 ? "5.1" : "4.2") + "\nbinary\nBINARY\n";
    s += "DATASET UNSTRUCTURED_GRID\nPOINTS 5 double\n";
    s += big_endian_all<double>({0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 0.1});
    if (version5) {
        s += "\nCELLS 4 11\nOFFSETS vtktypeint64\n" + big_endian_all<std::int64_t>({0, 4, 8, 11});
        s += "\nCONNECTIVITY vtktypeint64\n" + big_endian_all<std::int64_t>({0, 1, 2, 3, 1, 2, 3, 4, 0, 1, 2});
    } else {
        s += "\nCELLS 3 14\n" + big_endian_all<std::int32_t>({4, 0, 1, 2, 3, 4, 1, 2, 3, 4, 3, 0, 1, 2});
    }
    s += "\nCELL_TYPES 3\n" + big_endian_all<std::int32_t>({10, 10, 5});
    s += "\nCELL_DATA 3\nSCALARS label int 1\nLOOKUP_TABLE default\n" + big_endian_all<std::int32_t>({10, 13, 0});
    s += "\nVECTORS v float\n" + big_endian_all<float>({1, 2, 3, 4, 5, 6, 7, 8, 9});
    s += "\nSCALARS marker unsigned_char\nLOOKUP_TABLE default\n" + std::string("\0\0\x09", 3);
    s += "\nPOINT_DATA 5\nSCALARS point_marker float\nLOOKUP_TABLE default\n" + big_endian_all<float>({1, 2, 3, 4, 5});
    return s + "\n";
}

}  // namespace

TEST_CASE("legacy VTK: binary files", "[io]") {
    TempDir dir;
    for (const bool version5 : {false, true}) {
        DYNAMIC_SECTION("version " << (version5 ? "5.1" : "4.2")) {
            const std::string text = binary_vtk(version5);
            write_text(dir.file("b.vtk"), text);
            const MeshData d = read_mesh(dir.file("b.vtk"));
            REQUIRE(d.points.size() == 5);
            CHECK(d.points[4] == Vec3(1, 1, 0.1));
            REQUIRE(d.tets.size() == 2);
            CHECK(d.tets[1] == TetVertices{1, 2, 3, 4});
            CHECK(d.tet_labels == std::vector<int>{10, 13});  // 10 is a newline byte in the data
            REQUIRE(d.faces.size() == 1);
            CHECK(d.faces[0].marker == 9);
            CHECK(d.point_markers == std::vector<int>{1, 2, 3, 4, 5});
            for (const std::size_t cut : {std::size_t(120), text.size() / 2, text.size() - 30}) {
                write_text(dir.file("t.vtk"), text.substr(0, cut));
                const IoError e = io_error([&] { read_mesh(dir.file("t.vtk")); });
                CHECK(std::string(e.what()).find(dir.file("t.vtk")) != std::string::npos);
                CHECK(e.line() > 4);
            }
        }
    }
}

// ---------------------------------------------------------------------------
// malformed input: file name and line number

namespace {

struct BadCase {
    const char* name;
    const char* node;  // nullptr: use a good one
    const char* ele;
    long line;
    const char* bad_file;  // "node" or "ele"
    const char* fragment;
};

const char* const kGoodNode = "4 3 0 0\n0 0 0 0\n1 1 0 0\n2 0 1 0\n3 0 0 1\n";
const char* const kGoodEle = "1 4 0\n0 0 1 2 3\n";

const BadCase kTetgenCases[] = {
    {"truncated node", "4 3 0 0\n0 0 0 0\n1 1 0 0\n2 0 1 0\n", nullptr, 4, "node", "end of file"},
    {"truncated record", "4 3 0 0\n0 0 0 0\n1 1 0 0\n2 0 1 0\n3 0 0", nullptr, 5, "node", "z coordinate"},
    {"non-numeric", "4 3 0 0\n0 0 0 0\n1 1 0 0\n2 0 x1 0\n3 0 0 1\n", nullptr, 4, "node", "'x1'"},
    {"non-numeric header", "four 3 0 0\n", nullptr, 1, "node", "'four'"},
    {"extra vertex", "3 3 0 0\n0 0 0 0\n1 1 0 0\n2 0 1 0\n3 0 0 1\n", nullptr, 5, "node", "extra data"},
    {"extra value", "4 3 0 0\n0 0 0 0\n1 1 0 0 5\n2 0 1 0\n3 0 0 1\n", nullptr, 3, "node", "extra value"},
    {"index out of range", "4 3 0 0\n0 0 0 0\n1 1 0 0\n7 0 1 0\n3 0 0 1\n", nullptr, 4, "node", "out of range"},
    {"duplicate index", "4 3 0 0\n0 0 0 0\n1 1 0 0\n1 0 1 0\n3 0 0 1\n", nullptr, 4, "node", "duplicate"},
    {"bad first index", "4 3 0 0\n2 0 0 0\n1 1 0 0\n0 0 1 0\n3 0 0 1\n", nullptr, 2, "node", "0 or 1"},
    {"nan", "4 3 0 0\n0 0 0 0\n1 1 0 0\n2 0 nan 0\n3 0 0 1\n", nullptr, 4, "node", "non-finite"},
    {"inf", "4 3 0 0\n0 0 0 0\n\n1 1 0 0\n2 0 1 0\n3 0 0 -inf\n", nullptr, 6, "node", "non-finite"},
    {"overflow", "4 3 0 0\n0 0 0 0\n1 1e999 0 0\n2 0 1 0\n3 0 0 1\n", nullptr, 3, "node", "non-finite"},
    {"no vertices", "0 3 0 0\n", nullptr, 1, "node", "no vertices"},
    {"dimension 2", "# 2d\n4 2 0 0\n", nullptr, 2, "node", "dimension"},
    {"huge count", "2000000000 3 0 0\n0 0 0 0\n", nullptr, 1, "node", "truncated"},
    {"empty node file", "# nothing\n", nullptr, 1, "node", "empty"},
    {"no tets", nullptr, "0 4 0\n", 1, "ele", "no tetrahedra"},
    {"huge tet count", nullptr, "999999999999 4 0\n0 0 1 2 3\n", 1, "ele", "truncated"},
    {"truncated ele", nullptr, "2 4 0\n0 0 1 2 3\n", 2, "ele", "end of file"},
    {"missing tet vertex", nullptr, "1 4 0\n\n0 0 1 2\n", 3, "ele", "line ends"},
    {"tet vertex out of range", nullptr, "1 4 0\n0 0 1 2 4\n", 2, "ele", "out of range"},
    {"negative tet vertex", nullptr, "1 4 0\n0 0 -1 2 3\n", 2, "ele", "out of range"},
    {"repeated vertex", nullptr, "2 4 0\n0 0 1 2 3\n1 0 1 2 1\n", 3, "ele", "repeated"},
    {"bad nodes per tet", nullptr, "1 5 0\n0 0 1 2 3 0\n", 1, "ele", "4 or 10"},
    {"non-integer region", nullptr, "1 4 1\n0 0 1 2 3 1.5\n", 2, "ele", "integer"},
    {"non-numeric ele", nullptr, "1 4 0\n0 0 1 two 3\n", 2, "ele", "'two'"},
};

}  // namespace

TEST_CASE("TetGen: malformed input names the file and the line", "[io]") {
    TempDir dir;
    for (const BadCase& c : kTetgenCases) {
        DYNAMIC_SECTION(c.name) {
            write_text(dir.file("b.node"), c.node ? c.node : kGoodNode);
            write_text(dir.file("b.ele"), c.ele ? c.ele : kGoodEle);
            const std::string bad = std::string("b.") + c.bad_file;
            check_error([&] { read_mesh(dir.file("b")); }, dir.file(bad), c.line, c.fragment);
        }
    }
    SECTION("bad .face") {
        write_text(dir.file("b.node"), kGoodNode);
        write_text(dir.file("b.ele"), kGoodEle);
        write_text(dir.file("b.face"), "2 1\n0 0 1 2 5\n1 0 1 9 5\n");
        check_error([&] { read_mesh(dir.file("b.node")); }, dir.file("b.face"), 3, "out of range");
    }
    SECTION("1-based file referencing vertex 0") {
        write_text(dir.file("b.node"), "4 3 0 0\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n");
        write_text(dir.file("b.ele"), "1 4 0\n1 1 2 3 0\n");
        check_error([&] { read_mesh(dir.file("b.ele")); }, dir.file("b.ele"), 2, "[1, 4]");
    }
    SECTION("missing .ele") {
        write_text(dir.file("b.node"), kGoodNode);
        check_error([&] { read_mesh(dir.file("b.node")); }, dir.file("b.ele"), 0, "cannot open");
    }
}

namespace {

struct MeditCase {
    const char* name;
    const char* text;
    long line;
    const char* fragment;
};

const MeditCase kMeditCases[] = {
    {"truncated vertices", "MeshVersionFormatted 1\nDimension 3\nVertices\n4\n0 0 0 0\n1 0 0 0\n", 6, "end of file"},
    {"non-numeric", "MeshVersionFormatted 1\nDimension 3\nVertices\n4\n0 0 0 0\n1 0 zero 0\n", 6, "'zero'"},
    {"nan", "Dimension 3\nVertices\n1\n0 NaN 0 0\n", 4, "non-finite"},
    {"huge count", "Dimension 3\nVertices\n123456789012\n0 0 0 0\n", 3, "truncated"},
    {"bad dimension", "MeshVersionFormatted 1\nDimension 2\n", 2, "dimension"},
    {"tet index out of range", "Vertices\n4\n0 0 0 0\n1 0 0 0\n0 1 0 0\n0 0 1 0\nTetrahedra\n1\n1 2 3 5 0\n", 9,
     "out of range"},
    {"tet index zero", "Vertices\n4\n0 0 0 0\n1 0 0 0\n0 1 0 0\n0 0 1 0\nTetrahedra\n1\n0 1 2 3 0\n", 9,
     "out of range"},
    {"repeated vertex", "Vertices\n4\n0 0 0 0\n1 0 0 0\n0 1 0 0\n0 0 1 0\nTetrahedra\n2\n1 2 3 4 0\n1 2 3 3 0\n", 10,
     "repeated"},
    {"truncated tets", "Vertices\n4\n0 0 0 0\n1 0 0 0\n0 1 0 0\n0 0 1 0\nTetrahedra\n2\n1 2 3 4 0\n", 9, "end of file"},
    {"no tets", "Vertices\n4\n0 0 0 0\n1 0 0 0\n0 1 0 0\n0 0 1 0\nEnd\n", 7, "no Tetrahedra"},
    {"zero tets", "Vertices\n4\n0 0 0 0\n1 0 0 0\n0 1 0 0\n0 0 1 0\nTetrahedra\n0\n", 8, "no tetrahedra"},
    {"zero vertices", "MeshVersionFormatted 2\nVertices 0\n", 2, "no vertices"},
    {"tets before vertices", "Tetrahedra\n1\n1 2 3 4 0\n", 1, "before the Vertices"},
    {"unknown keyword", "Vertices\n1\n0 0 0 0\nBogus word\n", 4, "unknown keyword"},
    {"truncated skipped block", "Vertices\n1\n0 0 0 0\nEdges\n3\n1 1 0\n", 6, "end of file"},
    {"empty file", "", 1, "no Vertices"},
};

}  // namespace

TEST_CASE("Medit: malformed input names the file and the line", "[io]") {
    TempDir dir;
    for (const MeditCase& c : kMeditCases) {
        DYNAMIC_SECTION(c.name) {
            write_text(dir.file("b.mesh"), c.text);
            check_error([&] { read_mesh(dir.file("b.mesh")); }, dir.file("b.mesh"), c.line, c.fragment);
        }
    }
}

namespace {

const char* const kVtkHead =
    "# vtk DataFile Version 3.0\ntitle\nASCII\nDATASET UNSTRUCTURED_GRID\n"
    "POINTS 4 double\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n";  // lines 1-9

const MeditCase kVtkCases[] = {
    {"not vtk", "hello\nworld\nASCII\n", 1, "not a legacy VTK"},
    {"bad mode", "# vtk DataFile Version 3.0\nt\nTEXT\n", 3, "ASCII or BINARY"},
    {"truncated header", "# vtk DataFile Version 3.0\n", 1, "truncated"},
    {"polydata", "# vtk DataFile Version 3.0\nt\nASCII\nDATASET POLYDATA\n", 4, "POLYDATA"},
    {"bad coordinate",
     "# vtk DataFile Version 3.0\nt\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 2 float\n0 0 0\n1 y 0\n", 7, "'y'"},
    {"truncated points",
     "# vtk DataFile Version 3.0\nt\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 3 float\n0 0 0\n1 0 0\n", 7,
     "end of file"},
    {"hexahedron", "CELLS 1 9\n8 0 1 2 3 0 1 2 3\nCELL_TYPES 1\n12\n", 11, "hexahedron"},
    {"point id out of range", "CELLS 2 10\n4 0 1 2 3\n4 0 1 2 4\nCELL_TYPES 2\n10 10\n", 12, "out of range"},
    {"repeated vertex", "CELLS 1 5\n4 0 1 2 2\nCELL_TYPES 1\n10\n", 11, "repeated"},
    {"wrong point count", "CELLS 1 4\n3 0 1 2\nCELL_TYPES 1\n10\n", 11, "expected 4"},
    {"cells size mismatch", "CELLS 1 6\n4 0 1 2 3\nCELL_TYPES 1\n10\n", 10, "size"},
    {"cell types mismatch", "CELLS 1 5\n4 0 1 2 3\nCELL_TYPES 2\n10 10\n", 12, "CELL_TYPES"},
    {"no cell types", "CELLS 1 5\n4 0 1 2 3\n", 11, "CELL_TYPES"},
    {"cell data mismatch", "CELLS 1 5\n4 0 1 2 3\nCELL_TYPES 1\n10\nCELL_DATA 3\n", 14, "CELL_DATA"},
    {"non-integer label",
     "CELLS 1 5\n4 0 1 2 3\nCELL_TYPES 1\n10\nCELL_DATA 1\nSCALARS label float\nLOOKUP_TABLE default\n0.5\n", 17,
     "integers"},
    {"unknown keyword", "CELLS 1 5\n4 0 1 2 3\nCELL_TYPES 1\n10\nFOO 1\n", 14, "unknown keyword"},
    {"huge cell count", "CELLS 99999999999 5\n4 0 1 2 3\n", 10, "truncated"},
};

}  // namespace

TEST_CASE("legacy VTK: malformed input names the file and the line", "[io]") {
    TempDir dir;
    for (const MeditCase& c : kVtkCases) {
        DYNAMIC_SECTION(c.name) {
            const std::string text =
                c.text[0] == '#' || c.text[0] == 'h' ? std::string(c.text) : kVtkHead + std::string(c.text);
            write_text(dir.file("b.vtk"), text);
            check_error([&] { read_mesh(dir.file("b.vtk")); }, dir.file("b.vtk"), c.line, c.fragment);
        }
    }
}

TEST_CASE("missing files and unknown extensions", "[io]") {
    TempDir dir;
    for (const std::string name : {"none.node", "none.ele", "none", "none.mesh", "none.vtu", "none.vtk"}) {
        check_error([&] { read_mesh(dir.file(name)); }, dir.file("none"), 0, "cannot open");
    }
    check_error([&] { read_mesh(dir.file("x.stl")); }, "x.stl", 0, "extension");
    check_error([&] { write_mesh(dir.file("x.stl"), test::kuhn_cube(1)); }, "x.stl", 0, "extension");
    CHECK(dir.entries().empty());
    fs::create_directory(dir.file("d.mesh"));
    check_error([&] { read_mesh(dir.file("d.mesh")); }, "d.mesh", 0, "directory");
    CHECK(mesh_format("a/b.c/mesh") == MeshFormat::tetgen);
    CHECK(mesh_format("a.VTU") == MeshFormat::vtu);
    CHECK(mesh_format("a.ele") == MeshFormat::tetgen);
    CHECK(mesh_format("a.mesh") == MeshFormat::medit);
    CHECK(mesh_format("a.vtk") == MeshFormat::vtk_legacy);
}

// ---------------------------------------------------------------------------
// atomic writes

TEST_CASE("writing into a missing or non-directory location throws and leaves nothing", "[io]") {
    TempDir dir;
    const MeshData d = test::kuhn_cube(1);
    write_text(dir.file("plain_file"), "x");
    for (const std::string f : kFormats) {
        DYNAMIC_SECTION(f) {
            const std::string missing = dir.file("no_such_dir/" + (f == "base" ? std::string("out") : f));
            check_error([&] { write_mesh(missing, d); }, "no_such_dir", 0);
            const std::string under_file = dir.file("plain_file/" + (f == "base" ? std::string("out") : f));
            check_error([&] { write_mesh(under_file, d); }, "plain_file", 0);
            CHECK(dir.entries() == std::vector<std::string>{"plain_file"});
        }
    }
}

TEST_CASE("writing into a read-only directory throws and leaves nothing", "[io]") {
    if (::geteuid() == 0) return;  // root ignores directory permissions
    TempDir dir;
    fs::create_directory(dir.file("ro"));
    fs::permissions(dir.file("ro"), fs::perms::owner_read | fs::perms::owner_exec);
    for (const std::string f : kFormats) {
        const std::string path = dir.file("ro/" + (f == "base" ? std::string("out") : f));
        check_error([&] { write_mesh(path, test::kuhn_cube(1)); }, "ro", 0);
    }
    fs::permissions(dir.file("ro"), fs::perms::owner_all);
    CHECK(fs::is_empty(dir.file("ro")));
}

TEST_CASE("a failed write leaves the existing output untouched", "[io]") {
    TempDir dir;
    MeshData bad = test::kuhn_cube(1);
    bad.tets[3][2] = 100;  // out of range
    for (const std::string f : kFormats) {
        DYNAMIC_SECTION(f) {
            const std::string path = format_path(dir, f);
            write_mesh(path, test::kuhn_cube(1));
            const std::vector<std::string> before = dir.entries();
            std::vector<std::string> contents;
            for (const auto& name : before) contents.push_back(read_text(dir.file(name)));
            check_error([&] { write_mesh(path, bad); }, "out", 0, "vertex 100");
            MeshData nan_mesh = test::kuhn_cube(1);
            nan_mesh.points[2].y() = std::numeric_limits<double>::quiet_NaN();
            check_error([&] { write_mesh(path, nan_mesh); }, "out", 0, "non-finite");
            check_error([&] { write_mesh(path, MeshData{}); }, "out", 0, "no vertices");
            CHECK(dir.entries() == before);
            for (std::size_t i = 0; i < before.size(); ++i) CHECK(read_text(dir.file(before[i])) == contents[i]);
        }
    }
    SECTION("TetGen: one target is a directory, the others stay untouched") {
        write_text(dir.file("m.node"), "old node");
        fs::create_directory(dir.file("m.ele"));
        check_error([&] { write_mesh(dir.file("m"), test::kuhn_cube(1)); }, "m.ele", 0, "directory");
        CHECK(read_text(dir.file("m.node")) == "old node");
        CHECK(dir.entries() == std::vector<std::string>{"m.ele", "m.node"});
    }
}

// ---------------------------------------------------------------------------
// corpus and load_mesh

TEST_CASE("corpus meshes read with the tet counts of their .ele headers", "[io]") {
    for (const std::string& name : test::small_corpus()) {
        INFO(name);
        const MeshData d = read_mesh(test::data_path(name + ".node"));
        CHECK(static_cast<long>(d.tets.size()) == ele_header_count(test::data_path(name + ".ele")));
        const TetMesh mesh = load_mesh(test::data_path(name));
        CHECK(mesh.num_tets() == static_cast<int>(d.tets.size()));
    }
}

TEST_CASE("load_mesh prefixes invalid-mesh errors with the file name", "[io]") {
    TempDir dir;
    // Two copies of the same tet: not a valid tetrahedral mesh.
    write_text(dir.file("dup.node"), kGoodNode);
    write_text(dir.file("dup.ele"), "2 4 0\n0 0 1 2 3\n1 0 1 2 3\n");
    const IoError e = io_error([&] { load_mesh(dir.file("dup.ele")); });
    CHECK(std::string(e.what()).find(dir.file("dup.ele")) != std::string::npos);
    BuildReport report;
    const TetMesh ok = load_mesh(test::data_path("cube1k.node"), &report);
    CHECK(ok.num_tets() == 1350);
}
