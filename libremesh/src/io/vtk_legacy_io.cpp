// Legacy VTK (.vtk) unstructured grids, ASCII or BINARY, parsed by hand with
// line numbers; written as ASCII.
#include "io/formats.hpp"
#include "io/text_input.hpp"
#include "io/text_output.hpp"
#include "io/vtk_cells.hpp"

#include <cmath>
#include <cstring>
#include <string>
#include <string_view>

namespace remesh::io {

namespace {

/// Which data section attribute arrays currently belong to.
enum class Section { none, cells, points };

/// Binary element kinds of the legacy format (big-endian).
enum class Kind { bit, int8, uint8, int16, uint16, int32, uint32, int64, uint64, float32, float64 };

struct BinaryType {
    const char* name;
    Kind kind;
    int size;  // bytes per value (bit: 0)
};

constexpr BinaryType kBinaryTypes[] = {
    {"bit", Kind::bit, 0},
    {"char", Kind::int8, 1},
    {"signed_char", Kind::int8, 1},
    {"unsigned_char", Kind::uint8, 1},
    {"short", Kind::int16, 2},
    {"unsigned_short", Kind::uint16, 2},
    {"int", Kind::int32, 4},
    {"unsigned_int", Kind::uint32, 4},
    {"long", Kind::int64, 8},
    {"unsigned_long", Kind::uint64, 8},
    {"vtkidtype", Kind::int64, 8},
    {"vtktypeint64", Kind::int64, 8},
    {"vtktypeuint64", Kind::uint64, 8},
    {"float", Kind::float32, 4},
    {"double", Kind::float64, 8},
};

std::uint64_t load_be(const unsigned char* p, int size) {
    std::uint64_t v = 0;
    for (int i = 0; i < size; ++i) v = (v << 8) | p[i];
    return v;
}

/// A block of `count` values following a header line: ASCII tokens or binary data.
class Values {
public:
    Values(Tokenizer& tk, bool binary, std::string_view type, long count, const char* what)
        : m_tk(tk), m_binary(binary), m_count(count), m_what(what) {
        if (binary) start_binary(type);
    }
    /// The next value as an integer (binary floats must be integral).
    long next_int() {
        if (!m_binary) return m_tk.next_long(m_what);
        const double v = next_binary();
        if (v != std::floor(v) || std::abs(v) > 9.0e15) m_tk.fail_token(std::string("non-integer value in ") + m_what);
        return static_cast<long>(v);
    }
    double next_real() { return m_binary ? next_binary() : m_tk.next_double(m_what); }
    /// Skips the values not read yet.
    void skip_rest() {
        if (m_binary) return;
        for (; m_read < m_count; ++m_read) m_tk.next(m_what);
    }
    long line() const { return m_binary ? m_start_line : m_tk.token_line(); }

private:
    void start_binary(std::string_view type) {
        const BinaryType* t = nullptr;
        for (const auto& b : kBinaryTypes)
            if (iequals(type, b.name)) t = &b;
        if (!t) m_tk.fail_token("unsupported binary data type " + quoted(type));
        m_kind = t->kind;
        m_size = t->size;
        if (!m_tk.at_line_start()) m_tk.skip_line();  // the data start on the next line
        m_start_line = m_tk.line();
        const std::size_t count = static_cast<std::size_t>(m_count);
        const std::size_t bytes = m_kind == Kind::bit ? (count + 7) / 8 : count * static_cast<std::size_t>(m_size);
        m_data = reinterpret_cast<const unsigned char*>(m_tk.take_bytes(bytes, m_what));
    }
    double next_binary() {
        const std::size_t i = static_cast<std::size_t>(m_read++);
        if (m_kind == Kind::bit) return (m_data[i / 8] >> (7 - i % 8)) & 1;
        const std::uint64_t raw = load_be(m_data + i * static_cast<std::size_t>(m_size), m_size);
        switch (m_kind) {
            case Kind::int8:
                return static_cast<std::int8_t>(raw);
            case Kind::int16:
                return static_cast<std::int16_t>(raw);
            case Kind::int32:
                return static_cast<std::int32_t>(raw);
            case Kind::int64:
                return static_cast<double>(static_cast<std::int64_t>(raw));
            case Kind::float32: {
                const auto bits = static_cast<std::uint32_t>(raw);
                float f;
                std::memcpy(&f, &bits, sizeof f);
                return f;
            }
            case Kind::float64: {
                double d;
                std::memcpy(&d, &raw, sizeof d);
                return d;
            }
            default:
                return static_cast<double>(raw);  // unsigned kinds
        }
    }

    Tokenizer& m_tk;
    bool m_binary;
    long m_count;
    long m_read = 0;
    const char* m_what;
    Kind m_kind = Kind::float64;
    int m_size = 8;
    long m_start_line = 0;
    const unsigned char* m_data = nullptr;
};

struct LegacyParser {
    Tokenizer& tk;
    bool binary = false;
    VtkCells cells{};
    Section section = Section::none;
    long cell_count = -1;  // from CELLS

    void parse();

private:
    void keyword(std::string_view kw);
    bool attribute_keyword(std::string_view kw);
    void read_points();
    void read_cells();
    void read_cells_legacy(long n, long size, long line);
    void read_cells_offsets(long n_offsets, long size, long line);
    void read_cell_types();
    void begin_section(Section s);
    void read_scalars();
    void read_field();
    void read_values(std::string_view name, std::string_view type, long tuples, long components);
    void skip_values(std::string_view type, long count, const char* what);
    void skip_metadata();
    bool next_line_is(std::string_view keyword);
    long tuples() const;
    long product(long a, long b);
};

void LegacyParser::parse() {
    const std::string_view ds = tk.next("DATASET");
    if (!iequals(ds, "DATASET")) tk.fail_token("expected DATASET, found " + quoted(ds));
    const std::string_view type = tk.next("the dataset type");
    if (!iequals(type, "UNSTRUCTURED_GRID")) {
        tk.fail_token("unsupported dataset type " + quoted(type) + " (only UNSTRUCTURED_GRID)");
    }
    while (tk.skip_space()) keyword(tk.next("a keyword"));
}

void LegacyParser::keyword(std::string_view kw) {
    if (iequals(kw, "POINTS")) return read_points();
    if (iequals(kw, "CELLS")) return read_cells();
    if (iequals(kw, "CELL_TYPES")) return read_cell_types();
    if (iequals(kw, "CELL_DATA")) return begin_section(Section::cells);
    if (iequals(kw, "POINT_DATA")) return begin_section(Section::points);
    if (iequals(kw, "FIELD")) return read_field();
    if (iequals(kw, "METADATA")) return skip_metadata();
    if (section != Section::none && attribute_keyword(kw)) return;
    tk.fail_token("unknown keyword " + quoted(kw));
}

/// The attribute arrays other than SCALARS and FIELD, all skipped.
bool LegacyParser::attribute_keyword(std::string_view kw) {
    if (iequals(kw, "SCALARS")) {
        read_scalars();
    } else if (iequals(kw, "VECTORS") || iequals(kw, "NORMALS") || iequals(kw, "TENSORS") || iequals(kw, "TENSORS6")) {
        const long comps = iequals(kw, "TENSORS") ? 9 : iequals(kw, "TENSORS6") ? 6 : 3;
        tk.next("the array name");
        skip_values(tk.next("the data type"), product(tuples(), comps), "array values");
    } else if (iequals(kw, "TEXTURE_COORDINATES")) {
        tk.next("the array name");
        const long dim = tk.next_long("the dimension");
        skip_values(tk.next("the data type"), product(tuples(), dim), "texture coordinates");
    } else if (iequals(kw, "COLOR_SCALARS")) {
        tk.next("the array name");
        const long comps = tk.next_long("the number of values");
        skip_values(binary ? "unsigned_char" : "float", product(tuples(), comps), "color scalars");
    } else if (iequals(kw, "LOOKUP_TABLE")) {
        tk.next("the table name");
        skip_values(binary ? "unsigned_char" : "float", 4 * tk.next_count("table entries", 4), "lookup table");
    } else if (iequals(kw, "GLOBAL_IDS") || iequals(kw, "PEDIGREE_IDS")) {
        tk.next("the array name");
        skip_values(tk.next("the data type"), tuples(), "ids");
    } else {
        return false;
    }
    return true;
}

void LegacyParser::read_points() {
    if (!cells.points.empty()) tk.fail_token("duplicate POINTS section");
    const long n = tk.next_count("points", 3);
    const std::string_view type = tk.next("the point data type");
    if (n == 0) tk.fail_token("the mesh has no points");
    Values values(tk, binary, type, 3 * n, "point coordinates");
    cells.points.resize(static_cast<std::size_t>(n));
    for (Vec3& p : cells.points) {
        for (int c = 0; c < 3; ++c) {
            p[c] = values.next_real();
            if (!std::isfinite(p[c])) tk.fail(values.line(), "non-finite point coordinate");
        }
    }
}

/// In binary files text can only be recognised at the start of the next line.
bool LegacyParser::next_line_is(std::string_view keyword) {
    if (!binary) return iequals(tk.peek(), keyword);
    if (!tk.at_line_start()) tk.skip_line();
    return tk.starts_with(keyword);
}

void LegacyParser::read_cells() {
    if (cell_count >= 0) tk.fail_token("duplicate CELLS section");
    const long line = tk.token_line();
    const long n = tk.next_count("cells", 1);
    const long size = tk.next_count("cell entries", 1);
    if (next_line_is("OFFSETS")) return read_cells_offsets(n, size, line);
    read_cells_legacy(n, size, line);
}

/// Version <= 4: "CELLS n size", then per cell "npts id...".
void LegacyParser::read_cells_legacy(long n, long size, long line) {
    cell_count = n;
    cells.offsets.reserve(static_cast<std::size_t>(n) + 1);
    cells.cell_lines.reserve(static_cast<std::size_t>(n));
    cells.connectivity.reserve(static_cast<std::size_t>(size));
    Values values(tk, binary, "int", size, "cells");
    long used = 0;
    for (long c = 0; c < n; ++c) {
        if (used >= size)
            tk.fail(line,
                    "CELLS declares size " + std::to_string(size) + ", too small for " + std::to_string(n) + " cells");
        const long npts = values.next_int();
        cells.cell_lines.push_back(values.line());
        if (npts < 0 || npts >= size - used)
            tk.fail(values.line(), "cell " + std::to_string(c) + " exceeds the CELLS size " + std::to_string(size));
        used += npts + 1;
        for (long k = 0; k < npts; ++k) cells.connectivity.push_back(values.next_int());
        cells.offsets.push_back(static_cast<std::int64_t>(cells.connectivity.size()));
    }
    if (used != size)
        tk.fail(line, "CELLS declares size " + std::to_string(size) + " but the cells use " + std::to_string(used));
}

/// Version 5: "CELLS n_offsets n_connectivity", OFFSETS and CONNECTIVITY arrays.
void LegacyParser::read_cells_offsets(long n_offsets, long size, long line) {
    if (n_offsets < 1) tk.fail(line, "CELLS declares no offsets");
    cell_count = n_offsets - 1;
    tk.next("OFFSETS");
    Values offsets(tk, binary, tk.next("the offsets data type"), n_offsets, "cell offsets");
    cells.offsets.clear();
    for (long i = 0; i < n_offsets; ++i) {
        const long offset = offsets.next_int();
        if ((i == 0 && offset != 0) || (i > 0 && offset < cells.offsets.back()) || offset > size) {
            tk.fail(offsets.line(), "invalid cell offset " + std::to_string(offset));
        }
        cells.offsets.push_back(offset);
    }
    if (cells.offsets.back() != size)
        tk.fail(offsets.line(), "the last offset must equal the connectivity size " + std::to_string(size));
    const std::string_view kw = tk.next("CONNECTIVITY");
    if (!iequals(kw, "CONNECTIVITY")) tk.fail_token("expected CONNECTIVITY, found " + quoted(kw));
    Values ids(tk, binary, tk.next("the connectivity data type"), size, "cell connectivity");
    cells.connectivity.resize(static_cast<std::size_t>(size));
    cells.cell_lines.assign(static_cast<std::size_t>(cell_count), line);
    std::size_t c = 0;
    for (long k = 0; k < size; ++k) {
        cells.connectivity[static_cast<std::size_t>(k)] = ids.next_int();
        while (c < cells.cell_lines.size() && cells.offsets[c] == k) cells.cell_lines[c++] = ids.line();
    }
}

void LegacyParser::read_cell_types() {
    const long n = tk.next_count("cell types", 1);
    if (n != cell_count) {
        tk.fail_token("CELL_TYPES declares " + std::to_string(n) + " cells but CELLS declares " +
                      std::to_string(cell_count));
    }
    Values values(tk, binary, "int", n, "cell types");
    cells.types.resize(static_cast<std::size_t>(n));
    for (auto& type : cells.types) {
        const long t = values.next_int();
        if (t < 0 || t > 255) tk.fail(values.line(), "invalid cell type " + std::to_string(t));
        type = static_cast<std::uint8_t>(t);
    }
}

void LegacyParser::begin_section(Section s) {
    const long n = tk.next_long(s == Section::cells ? "the number of cells" : "the number of points");
    const long expected = s == Section::cells ? cell_count : static_cast<long>(cells.points.size());
    if (n != expected) {
        tk.fail_token(std::string(s == Section::cells ? "CELL_DATA" : "POINT_DATA") + " declares " + std::to_string(n) +
                      " tuples, the mesh has " + std::to_string(expected));
    }
    section = s;
}

long LegacyParser::tuples() const {
    return section == Section::cells ? cell_count : static_cast<long>(cells.points.size());
}

/// a * b values, which must fit into the rest of the file.
long LegacyParser::product(long a, long b) {
    const long limit = static_cast<long>(tk.remaining());
    if (a < 0 || b < 0 || (a > 0 && b > limit / a + 1)) tk.fail_token("array size exceeds the file size");
    return a * b;
}

void LegacyParser::read_scalars() {
    const std::string name(tk.next("the array name"));
    const std::string type(tk.next("the data type"));
    long comps = 1;
    if (tk.more_on_line()) comps = tk.next_long("the number of components", true);
    if (comps < 1 || comps > 4) tk.fail_token("invalid number of components " + std::to_string(comps));
    if (next_line_is("LOOKUP_TABLE")) {
        tk.next("LOOKUP_TABLE");
        tk.next("the lookup table name");
    }
    read_values(name, type, tuples(), comps);
}

void LegacyParser::read_field() {
    tk.next("the field name");
    const long arrays = tk.next_count("field arrays", 4);
    for (long a = 0; a < arrays; ++a) {
        const std::string name(tk.next("the array name"));
        const long comps = tk.next_long("the number of components");
        const long n = tk.next_long("the number of tuples");
        const std::string type(tk.next("the data type"));
        const long count = product(n, comps);
        const bool attribute = section != Section::none && n == tuples();
        if (attribute)
            read_values(name, type, n, comps);
        else
            skip_values(type, count, "field values");
        if (iequals(tk.peek(), "METADATA")) {
            tk.next("METADATA");
            skip_metadata();
        }
    }
}

/// Values of an attribute array; kept (first component) if it is a known one.
void LegacyParser::read_values(std::string_view name, std::string_view type, long n, long comps) {
    std::vector<int>* target = nullptr;
    if (section == Section::cells && is_label_name(name) && cells.labels.empty()) target = &cells.labels;
    if (section == Section::cells && is_marker_name(name) && cells.markers.empty()) target = &cells.markers;
    if (section == Section::points && is_point_marker_name(name) && cells.point_markers.empty())
        target = &cells.point_markers;
    if (!target) return skip_values(type, product(n, comps), "array values");
    Values values(tk, binary, type, product(n, comps), "array values");
    target->resize(static_cast<std::size_t>(n));
    for (long i = 0; i < n; ++i) {
        for (long c = 0; c < comps; ++c) {
            const double v = values.next_real();
            if (c == 0 && !to_int_exact(v, (*target)[static_cast<std::size_t>(i)])) {
                tk.fail(values.line(), "array " + quoted(name) + " must hold integers, found " + std::to_string(v));
            }
        }
    }
}

void LegacyParser::skip_values(std::string_view type, long count, const char* what) {
    if (count < 0 || static_cast<std::size_t>(count) > tk.remaining()) tk.fail_token(std::string("too many ") + what);
    Values(tk, binary, type, count, what).skip_rest();
}

/// METADATA blocks (VTK 9 writers) run to the next blank line.
void LegacyParser::skip_metadata() {
    tk.skip_line();
    while (tk.more_on_line()) tk.skip_line();
}

/// Splits the three header lines; returns the offset of line 4.
std::size_t parse_header(const std::string& path, std::string_view text, bool& binary) {
    std::size_t pos = 0;
    std::string lines[3];
    for (int i = 0; i < 3; ++i) {
        const std::size_t nl = text.find('\n', pos);
        if (nl == std::string::npos) throw IoError(path, i > 0 ? i : 1, "truncated legacy VTK header");
        lines[i] = std::string(text.substr(pos, nl - pos));
        pos = nl + 1;
    }
    if (lines[0].rfind("# vtk DataFile Version", 0) != 0)
        throw IoError(path, 1, "not a legacy VTK file (missing '# vtk DataFile Version')");
    std::string mode = lines[2];
    while (!mode.empty() && (mode.back() == '\r' || mode.back() == ' ' || mode.back() == '\t')) mode.pop_back();
    binary = iequals(mode, "BINARY");
    if (!binary && !iequals(mode, "ASCII")) throw IoError(path, 3, "expected ASCII or BINARY, found " + quoted(mode));
    return pos;
}

void write_int_scalars(TextWriter& out, const char* name, const std::vector<int>& values, std::size_t total) {
    out.put("SCALARS ");
    out.put(name);
    out.put(" int 1\nLOOKUP_TABLE default\n");
    for (std::size_t i = 0; i < total; ++i) {
        out.put_int(i < values.size() ? values[i] : 0);
        out.put('\n');
    }
}

void write_cells(TextWriter& out, const MeshData& data) {
    const std::size_t nt = data.tets.size(), nf = data.faces.size();
    out.put("CELLS ");
    out.put_int(static_cast<long>(nt + nf));
    out.put(' ');
    out.put_int(static_cast<long>(5 * nt + 4 * nf));
    out.put('\n');
    for (const TetVertices& t : data.tets) {
        out.put('4');
        for (const VertexId v : t) {
            out.put(' ');
            out.put_int(v);
        }
        out.put('\n');
    }
    for (const MarkedFace& f : data.faces) {
        out.put('3');
        for (const VertexId v : f.v) {
            out.put(' ');
            out.put_int(v);
        }
        out.put('\n');
    }
    out.put("CELL_TYPES ");
    out.put_int(static_cast<long>(nt + nf));
    out.put('\n');
    for (std::size_t i = 0; i < nt; ++i) out.put("10\n");
    for (std::size_t i = 0; i < nf; ++i) out.put("5\n");
}

void write_body(TextWriter& out, const MeshData& data) {
    out.put("# vtk DataFile Version 3.0\nlibremesh\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS ");
    out.put_int(static_cast<long>(data.points.size()));
    out.put(" double\n");
    for (const Vec3& p : data.points) {
        out.put_double(p.x());
        out.put(' ');
        out.put_double(p.y());
        out.put(' ');
        out.put_double(p.z());
        out.put('\n');
    }
    write_cells(out, data);
    const std::size_t nt = data.tets.size(), nf = data.faces.size();
    if (!data.tet_labels.empty() || nf > 0) {
        out.put("CELL_DATA ");
        out.put_int(static_cast<long>(nt + nf));
        out.put('\n');
        if (!data.tet_labels.empty()) write_int_scalars(out, "label", data.tet_labels, nt + nf);
        if (nf > 0) {
            std::vector<int> markers(nt, 0);
            for (const MarkedFace& f : data.faces) markers.push_back(f.marker);
            write_int_scalars(out, "marker", markers, nt + nf);
        }
    }
    if (!data.point_markers.empty()) {
        out.put("POINT_DATA ");
        out.put_int(static_cast<long>(data.points.size()));
        out.put('\n');
        write_int_scalars(out, "point_marker", data.point_markers, data.points.size());
    }
}

}  // namespace

MeshData read_vtk_legacy(const std::string& path) { return read_vtk_legacy_text(path, read_file(path)); }

MeshData read_vtk_legacy_text(const std::string& path, std::string_view text) {
    bool binary = false;
    const std::size_t body = parse_header(path, text, binary);
    Tokenizer tk(path, text.substr(body), false, 4);
    LegacyParser parser{tk, binary};
    parser.parse();
    if (parser.cells.points.empty()) tk.fail(tk.token_line(), "no POINTS section");
    if (parser.cell_count < 0) tk.fail(tk.token_line(), "no CELLS section");
    if (parser.cells.types.size() != static_cast<std::size_t>(parser.cell_count))
        tk.fail(tk.token_line(), "no CELL_TYPES section");
    return vtk_to_mesh(path, std::move(parser.cells));
}

void write_vtk_legacy(const std::string& path, const MeshData& data) {
    check_for_write(path, data);
    AtomicFiles files({path});
    TextWriter out(files.temp(0), files.target(0));
    write_body(out, data);
    out.finish();
    files.commit();
}

}  // namespace remesh::io
