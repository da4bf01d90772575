// Medit ASCII .mesh reading and writing.
#include "io/formats.hpp"
#include "io/text_input.hpp"
#include "io/text_output.hpp"

#include <string>
#include <string_view>

namespace remesh::io {

namespace {

/// Tokens per entity of the blocks skipped by the reader.
struct SkippedBlock {
    const char* keyword;
    int tokens;
};

constexpr SkippedBlock kSkipped[] = {
    {"Edges", 3},
    {"Quadrilaterals", 5},
    {"Prisms", 7},
    {"Pyramids", 6},
    {"Hexahedra", 9},
    {"Corners", 1},
    {"Ridges", 1},
    {"RequiredVertices", 1},
    {"RequiredEdges", 1},
    {"RequiredTriangles", 1},
    {"RequiredQuadrilaterals", 1},
    {"RequiredTetrahedra", 1},
    {"Normals", 3},
    {"Tangents", 3},
    {"NormalAtVertices", 2},
    {"NormalAtTriangleVertices", 3},
    {"NormalAtQuadrilateralVertices", 3},
    {"TangentAtVertices", 2},
    {"TangentAtEdges", 3},
    {"EdgesP2", 4},
    {"TrianglesP2", 7},
    {"TetrahedraP2", 11},
};

int skipped_tokens(std::string_view keyword) {
    for (const auto& block : kSkipped)
        if (iequals(keyword, block.keyword)) return block.tokens;
    return 0;
}

/// A 1-based vertex reference, converted to 0-based.
VertexId read_ref(Tokenizer& tk, long nv) {
    const long v = tk.next_long("a vertex index");
    if (v < 1 || v > nv) {
        tk.fail_token("vertex index " + std::to_string(v) + " out of range [1, " + std::to_string(nv) + "]");
    }
    return static_cast<VertexId>(v - 1);
}

bool has_repeat(const VertexId* v, int n) {
    for (int a = 0; a < n; ++a)
        for (int b = a + 1; b < n; ++b)
            if (v[a] == v[b]) return true;
    return false;
}

void read_vertices(Tokenizer& tk, MeshData& data) {
    if (!data.points.empty()) tk.fail_token("duplicate Vertices block");
    const long n = tk.next_count("vertices", 4);
    if (n == 0) tk.fail_token("the mesh has no vertices");
    if (n > 2147483647L) tk.fail_token("too many vertices for 32-bit vertex ids");
    data.points.resize(static_cast<std::size_t>(n));
    data.point_markers.resize(static_cast<std::size_t>(n));
    for (std::size_t i = 0; i < data.points.size(); ++i) {
        Vec3& p = data.points[i];
        p.x() = tk.next_finite("a vertex x coordinate");
        p.y() = tk.next_finite("a vertex y coordinate");
        p.z() = tk.next_finite("a vertex z coordinate");
        data.point_markers[i] = tk.next_int("a vertex reference");
    }
}

void require_vertices(Tokenizer& tk, const MeshData& data, std::string_view keyword) {
    if (data.points.empty()) tk.fail_token(std::string(keyword) + " block before the Vertices block");
}

void read_tetrahedra(Tokenizer& tk, MeshData& data) {
    require_vertices(tk, data, "Tetrahedra");
    if (!data.tets.empty()) tk.fail_token("duplicate Tetrahedra block");
    const long n = tk.next_count("tetrahedra", 5);
    if (n == 0) tk.fail_token("the mesh has no tetrahedra");
    const long nv = static_cast<long>(data.points.size());
    data.tets.resize(static_cast<std::size_t>(n));
    data.tet_labels.resize(static_cast<std::size_t>(n));
    for (std::size_t i = 0; i < data.tets.size(); ++i) {
        TetVertices& t = data.tets[i];
        t[0] = read_ref(tk, nv);
        const long line = tk.token_line();
        for (int j = 1; j < 4; ++j) t[j] = read_ref(tk, nv);
        data.tet_labels[i] = tk.next_int("a tetrahedron reference");
        if (has_repeat(t.data(), 4)) tk.fail(line, "tetrahedron " + std::to_string(i + 1) + " has a repeated vertex");
    }
}

void read_triangles(Tokenizer& tk, MeshData& data) {
    require_vertices(tk, data, "Triangles");
    const long n = tk.next_count("triangles", 4);
    const long nv = static_cast<long>(data.points.size());
    data.faces.reserve(data.faces.size() + static_cast<std::size_t>(n));
    for (long i = 0; i < n; ++i) {
        MarkedFace f;
        for (int j = 0; j < 3; ++j) f.v[j] = read_ref(tk, nv);
        f.marker = tk.next_int("a triangle reference");
        if (has_repeat(f.v.data(), 3)) tk.fail_token("triangle " + std::to_string(i + 1) + " has a repeated vertex");
        data.faces.push_back(f);
    }
}

void skip_tokens(Tokenizer& tk, const char* what, int tokens) {
    const long n = tk.next_count(what, tokens);
    for (long i = 0; i < n * tokens; ++i) tk.next(what);
}

/// An unknown block "Keyword count": skips count non-empty lines.
void skip_lines(Tokenizer& tk, std::string_view keyword) {
    if (!tk.skip_space()) tk.fail_eof("the entity count");
    const std::string_view token = tk.next("the entity count");
    const char first = token.empty() ? 'x' : token[0];
    if (first < '0' || first > '9') tk.fail_token("unknown keyword " + quoted(keyword));
    const long n = tk.to_long(token, "the entity count");
    tk.skip_line();
    for (long i = 0; i < n; ++i) {
        if (!tk.skip_space()) tk.fail_eof(std::string(keyword).c_str());
        tk.skip_line();
    }
}

void read_keyword(Tokenizer& tk, std::string_view keyword, MeshData& data) {
    if (iequals(keyword, "MeshVersionFormatted")) {
        tk.next_int("the mesh version");
    } else if (iequals(keyword, "Dimension")) {
        const int dim = tk.next_int("the dimension");
        if (dim != 3) tk.fail_token("dimension must be 3, found " + std::to_string(dim));
    } else if (iequals(keyword, "Vertices")) {
        read_vertices(tk, data);
    } else if (iequals(keyword, "Tetrahedra")) {
        read_tetrahedra(tk, data);
    } else if (iequals(keyword, "Triangles")) {
        read_triangles(tk, data);
    } else if (const int tokens = skipped_tokens(keyword)) {
        skip_tokens(tk, std::string(keyword).c_str(), tokens);
    } else {
        skip_lines(tk, keyword);
    }
}

void write_body(TextWriter& out, const MeshData& data) {
    out.put("MeshVersionFormatted 2\nDimension 3\n\nVertices\n");
    out.put_int(static_cast<long>(data.points.size()));
    out.put('\n');
    for (std::size_t i = 0; i < data.points.size(); ++i) {
        for (int c = 0; c < 3; ++c) {
            out.put_double(data.points[i][c]);
            out.put(' ');
        }
        out.put_int(data.point_markers.empty() ? 0 : data.point_markers[i]);
        out.put('\n');
    }
    if (!data.faces.empty()) {
        out.put("\nTriangles\n");
        out.put_int(static_cast<long>(data.faces.size()));
        out.put('\n');
        for (const MarkedFace& f : data.faces) {
            for (const VertexId v : f.v) {
                out.put_int(v + 1L);
                out.put(' ');
            }
            out.put_int(f.marker);
            out.put('\n');
        }
    }
    out.put("\nTetrahedra\n");
    out.put_int(static_cast<long>(data.tets.size()));
    out.put('\n');
    for (std::size_t i = 0; i < data.tets.size(); ++i) {
        for (const VertexId v : data.tets[i]) {
            out.put_int(v + 1L);
            out.put(' ');
        }
        out.put_int(data.tet_labels.empty() ? 0 : data.tet_labels[i]);
        out.put('\n');
    }
    out.put("\nEnd\n");
}

}  // namespace

MeshData read_medit(const std::string& path) { return read_medit_text(path, read_file(path)); }

MeshData read_medit_text(const std::string& path, std::string_view text) {
    Tokenizer tk(path, text, true);
    MeshData data;
    while (tk.skip_space()) {
        const std::string_view keyword = tk.next("a keyword");
        if (iequals(keyword, "End")) break;
        read_keyword(tk, keyword, data);
    }
    if (data.points.empty()) tk.fail(tk.token_line(), "no Vertices block");
    if (data.tets.empty()) tk.fail(tk.token_line(), "no Tetrahedra block");
    return data;
}

void write_medit(const std::string& path, const MeshData& data) {
    check_for_write(path, data);
    AtomicFiles files({path});
    TextWriter out(files.temp(0), files.target(0));
    write_body(out, data);
    out.finish();
    files.commit();
}

}  // namespace remesh::io
