// TetGen .node / .ele / .face reading and writing.
#include "io/formats.hpp"
#include "io/text_input.hpp"
#include "io/text_output.hpp"

#include <string>
#include <string_view>
#include <vector>

namespace remesh::io {

namespace {

constexpr long kMaxVertices = 2147483647L;

/// Fields of a header line: a count followed by up to three optional integers.
struct Header {
    long count = 0;
    long line = 0;
    int fields[3] = {0, 0, 0};
};

Header read_header(Tokenizer& tk, const char* what, int tokens_per_record, const int (&defaults)[3], int nfields) {
    if (!tk.skip_space())
        tk.fail(tk.token_line(), std::string("empty file: expected the header line with the number of ") + what);
    Header h;
    h.count = tk.next_count(what, tokens_per_record, true);
    h.line = tk.token_line();
    for (int i = 0; i < 3; ++i) h.fields[i] = defaults[i];
    for (int i = 0; i < nfields && tk.more_on_line(); ++i) h.fields[i] = tk.next_int("header field", true);
    tk.expect_line_end("the header");
    return h;
}

/// Positions the tokenizer on record i of n, or reports a truncated file.
void begin_record(Tokenizer& tk, long i, long n, const char* what) {
    if (!tk.skip_space()) {
        tk.fail(tk.token_line(), "unexpected end of file: the header declares " + std::to_string(n) + " " + what +
                                     ", found " + std::to_string(i));
    }
}

void expect_end(Tokenizer& tk, long n, const char* what) {
    if (!tk.skip_space()) return;
    tk.next(what);
    tk.fail_token("extra data after the " + std::to_string(n) + " " + what + " declared in the header");
}

/// A vertex reference of .ele/.face, converted to 0-based.
VertexId read_vertex_ref(Tokenizer& tk, int first, long nv) {
    const long v = tk.next_long("vertex index", true);
    if (v < first || v >= first + nv) {
        tk.fail_token("vertex index " + std::to_string(v) + " out of range [" + std::to_string(first) + ", " +
                      std::to_string(first + nv - 1) + "]");
    }
    return static_cast<VertexId>(v - first);
}

/// Reads base.node into data.points / point_markers; returns the first index.
int read_node(const std::string& path, std::string_view text, MeshData& data) {
    Tokenizer tk(path, text, true);
    const Header h = read_header(tk, "vertices", 4, {3, 0, 0}, 3);
    const int attributes = h.fields[1];
    const bool markers = h.fields[2] != 0;
    if (h.fields[0] != 3) tk.fail(h.line, "dimension must be 3, found " + std::to_string(h.fields[0]));
    if (attributes < 0) tk.fail(h.line, "negative number of attributes");
    if (h.count == 0) tk.fail(h.line, "the mesh has no vertices");
    if (h.count > kMaxVertices) tk.fail(h.line, "too many vertices for 32-bit vertex ids");

    const long n = h.count;
    data.points.assign(static_cast<std::size_t>(n), Vec3::Zero());
    if (markers) data.point_markers.assign(static_cast<std::size_t>(n), 0);
    std::vector<char> seen(static_cast<std::size_t>(n), 0);
    int first = 0;
    for (long i = 0; i < n; ++i) {
        begin_record(tk, i, n, "vertices");
        const long index = tk.next_long("vertex index", true);
        if (i == 0) {
            if (index != 0 && index != 1)
                tk.fail_token("the first vertex index must be 0 or 1, found " + std::to_string(index));
            first = static_cast<int>(index);
        }
        const long k = index - first;
        if (k < 0 || k >= n) {
            tk.fail_token("vertex index " + std::to_string(index) + " out of range [" + std::to_string(first) + ", " +
                          std::to_string(first + n - 1) + "]");
        }
        if (seen[static_cast<std::size_t>(k)]) tk.fail_token("duplicate vertex index " + std::to_string(index));
        seen[static_cast<std::size_t>(k)] = 1;
        Vec3& p = data.points[static_cast<std::size_t>(k)];
        p.x() = tk.next_finite("the x coordinate", true);
        p.y() = tk.next_finite("the y coordinate", true);
        p.z() = tk.next_finite("the z coordinate", true);
        for (int a = 0; a < attributes; ++a) tk.next_double("a vertex attribute", true);
        if (markers) data.point_markers[static_cast<std::size_t>(k)] = tk.next_int("the boundary marker", true);
        tk.expect_line_end("the vertex record");
    }
    expect_end(tk, n, "vertices");
    return first;
}

void check_distinct(Tokenizer& tk, const VertexId* v, int n, long line, const char* what, long index) {
    for (int a = 0; a < n; ++a)
        for (int b = a + 1; b < n; ++b)
            if (v[a] == v[b]) tk.fail(line, std::string(what) + " " + std::to_string(index) + " has a repeated vertex");
}

void read_ele(const std::string& path, std::string_view text, int first, MeshData& data) {
    Tokenizer tk(path, text, true);
    const Header h = read_header(tk, "tetrahedra", 5, {4, 0, 0}, 2);
    const int nodes = h.fields[0];
    const int attributes = h.fields[1];
    if (nodes != 4 && nodes != 10)
        tk.fail(h.line, "nodes per tetrahedron must be 4 or 10, found " + std::to_string(nodes));
    if (attributes < 0) tk.fail(h.line, "negative number of attributes");
    if (h.count == 0) tk.fail(h.line, "the mesh has no tetrahedra");

    const long nv = static_cast<long>(data.points.size());
    data.tets.resize(static_cast<std::size_t>(h.count));
    if (attributes > 0) data.tet_labels.resize(static_cast<std::size_t>(h.count));
    for (long i = 0; i < h.count; ++i) {
        begin_record(tk, i, h.count, "tetrahedra");
        const long index = tk.next_long("tetrahedron index", true);
        const long line = tk.token_line();
        TetVertices& t = data.tets[static_cast<std::size_t>(i)];
        for (int j = 0; j < nodes; ++j) {
            const VertexId v = read_vertex_ref(tk, first, nv);
            if (j < 4) t[j] = v;
        }
        for (int a = 0; a < attributes; ++a) {
            const double value = tk.next_double("a tetrahedron attribute", true);
            if (a == 0 && !to_int_exact(value, data.tet_labels[static_cast<std::size_t>(i)])) {
                tk.fail_token("the region attribute must be an integer, found " + std::to_string(value));
            }
        }
        tk.expect_line_end("the tetrahedron record");
        check_distinct(tk, t.data(), 4, line, "tetrahedron", index);
    }
    expect_end(tk, h.count, "tetrahedra");
}

void read_face(const std::string& path, std::string_view text, int first, MeshData& data) {
    Tokenizer tk(path, text, true);
    const Header h = read_header(tk, "faces", 4, {0, 0, 0}, 1);
    const bool markers = h.fields[0] != 0;
    const long nv = static_cast<long>(data.points.size());
    data.faces.resize(static_cast<std::size_t>(h.count));
    for (long i = 0; i < h.count; ++i) {
        begin_record(tk, i, h.count, "faces");
        const long index = tk.next_long("face index", true);
        const long line = tk.token_line();
        MarkedFace& f = data.faces[static_cast<std::size_t>(i)];
        for (int j = 0; j < 3; ++j) f.v[j] = read_vertex_ref(tk, first, nv);
        if (markers) f.marker = tk.next_int("the boundary marker", true);
        tk.skip_line();  // tolerate extra columns (e.g. adjacent tets written by tetgen -nn)
        check_distinct(tk, f.v.data(), 3, line, "face", index);
    }
    expect_end(tk, h.count, "faces");
}

void write_node(TextWriter& out, const MeshData& data) {
    const bool markers = !data.point_markers.empty();
    out.put_int(static_cast<long>(data.points.size()));
    out.put(markers ? " 3 0 1\n" : " 3 0 0\n");
    for (std::size_t i = 0; i < data.points.size(); ++i) {
        out.put_int(static_cast<long>(i));
        for (int c = 0; c < 3; ++c) {
            out.put(' ');
            out.put_double(data.points[i][c]);
        }
        if (markers) {
            out.put(' ');
            out.put_int(data.point_markers[i]);
        }
        out.put('\n');
    }
}

void write_ele(TextWriter& out, const MeshData& data) {
    const bool labels = !data.tet_labels.empty();
    out.put_int(static_cast<long>(data.tets.size()));
    out.put(labels ? " 4 1\n" : " 4 0\n");
    for (std::size_t i = 0; i < data.tets.size(); ++i) {
        out.put_int(static_cast<long>(i));
        for (const VertexId v : data.tets[i]) {
            out.put(' ');
            out.put_int(v);
        }
        if (labels) {
            out.put(' ');
            out.put_int(data.tet_labels[i]);
        }
        out.put('\n');
    }
}

void write_face(TextWriter& out, const MeshData& data) {
    out.put_int(static_cast<long>(data.faces.size()));
    out.put(" 1\n");
    for (std::size_t i = 0; i < data.faces.size(); ++i) {
        out.put_int(static_cast<long>(i));
        for (const VertexId v : data.faces[i].v) {
            out.put(' ');
            out.put_int(v);
        }
        out.put(' ');
        out.put_int(data.faces[i].marker);
        out.put('\n');
    }
}

}  // namespace

// Each file is read only once the previous one parsed, so that the first
// error reported is the same as when reading them one by one.
MeshData read_tetgen(const std::string& base) {
    MeshData data;
    const int first = read_node(base + ".node", read_file(base + ".node"), data);
    read_ele(base + ".ele", read_file(base + ".ele"), first, data);
    const std::string face = base + ".face";
    if (is_regular_file(face)) read_face(face, read_file(face), first, data);
    return data;
}

MeshData read_tetgen_text(const std::string& base, std::string_view node, std::string_view ele,
                          const std::string_view* face) {
    MeshData data;
    const int first = read_node(base + ".node", node, data);
    read_ele(base + ".ele", ele, first, data);
    if (face) read_face(base + ".face", *face, first, data);
    return data;
}

void write_tetgen(const std::string& base, const MeshData& data) {
    check_for_write(base + ".node", data);
    std::vector<std::string> targets = {base + ".node", base + ".ele"};
    // A stale base.face would be read back with the new mesh: replace it too.
    if (!data.faces.empty() || is_regular_file(base + ".face")) targets.push_back(base + ".face");
    AtomicFiles files(targets);
    {
        TextWriter out(files.temp(0), files.target(0));
        write_node(out, data);
        out.finish();
    }
    {
        TextWriter out(files.temp(1), files.target(1));
        write_ele(out, data);
        out.finish();
    }
    if (targets.size() == 3) {
        TextWriter out(files.temp(2), files.target(2));
        write_face(out, data);
        out.finish();
    }
    files.commit();
}

}  // namespace remesh::io
