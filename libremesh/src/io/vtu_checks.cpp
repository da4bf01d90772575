// The checks a .vtu file passes before VTK's XML reader sees it (see vtu_checks.hpp).
#include "io/vtu_checks.hpp"

#include <remesh/error.hpp>

#include "io/text_input.hpp"
#include "io/vtk_support.hpp"

#include <vtkBase64Utilities.h>
#include <vtkDataCompressor.h>
#include <vtkLZ4DataCompressor.h>
#include <vtkLZMADataCompressor.h>
#include <vtkSmartPointer.h>
#include <vtkType.h>
#include <vtkXMLDataElement.h>
#include <vtkXMLDataParser.h>
#include <vtkZLibDataCompressor.h>

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <string_view>
#include <vector>

namespace remesh::io {

namespace {

/// zlib's largest compression ratio is about 1032:1; LZ4's and LZMA's are
/// below that.
constexpr double kMaxCompressionRatio = 1100.0;

/// A complete VTK XML file ends with its closing tag; VTK itself does not
/// always notice when the last appended array is cut short.
void check_complete(const std::string& path) {
    if (read_file_tail(path, 256).find("</VTKFile>") == std::string::npos) {
        throw IoError(path, 0, "truncated VTU file (no closing </VTKFile> tag)");
    }
}

/// Sum of the integer attribute `name="N"` over the tags of `header` ("" -> -1 if absent).
long sum_attribute(std::string_view header, std::string_view name) {
    long total = -1;
    for (std::size_t at = header.find(name); at != std::string_view::npos; at = header.find(name, at + 1)) {
        const std::size_t open = at + name.size();
        if (header.substr(open, 2) != "=\"") continue;
        long value = -1;
        const char* first = header.data() + open + 2;
        const auto [ptr, ec] = std::from_chars(first, header.data() + header.size(), value);
        if (ec != std::errc() || value < 0) return -1;
        total = (total < 0 ? 0 : total) + std::min(value, 1L << 50);
    }
    return total;
}

/// VTK allocates the arrays from the Piece sizes before reading any data, so
/// a corrupt NumberOfPoints/NumberOfCells must be caught first: each point
/// needs at least 12 bytes and each cell 2 (times zlib's maximal ratio if
/// the file is compressed).
void check_piece_sizes(const std::string& path) {
    const FileText text = read_file_head(path, 1 << 20);
    const std::string_view header = text.view().substr(0, text.view().find("<AppendedData"));
    const auto bytes = static_cast<double>(file_size(path));
    const double ratio = header.find("compressor=") != std::string_view::npos ? kMaxCompressionRatio : 1.0;
    const long points = sum_attribute(header, "NumberOfPoints");
    const long cells = sum_attribute(header, "NumberOfCells");
    if (points > 0 && 12.0 * static_cast<double>(points) > bytes * ratio) {
        throw IoError(path, 0,
                      "NumberOfPoints=" + std::to_string(points) + " is too large for the file size (corrupt file?)");
    }
    if (cells > 0 && 2.0 * static_cast<double>(cells) > bytes * ratio) {
        throw IoError(path, 0,
                      "NumberOfCells=" + std::to_string(cells) + " is too large for the file size (corrupt file?)");
    }
}

/// The value of attribute `name="..."` in the tag starting at `tag` ("" if absent).
std::string_view tag_attribute(std::string_view header, std::size_t tag, std::string_view name) {
    const std::size_t close = header.find('>', tag);
    const std::string_view text = header.substr(tag, close == std::string_view::npos ? close : close - tag);
    for (std::size_t at = text.find(name); at != std::string_view::npos; at = text.find(name, at + 1)) {
        const bool word = at > 0 && (text[at - 1] == ' ' || text[at - 1] == '\t' || text[at - 1] == '\n');
        if (!word || text.substr(at + name.size(), 2) != "=\"") continue;
        const std::size_t begin = at + name.size() + 2, end = text.find('"', begin);
        return end == std::string_view::npos ? std::string_view() : text.substr(begin, end - begin);
    }
    return {};
}

/// VTK 9.1 dereferences a null pointer (SIGSEGV) when a CellData section
/// holds two arrays of the same name; PointData ones are ambiguous for the
/// size and tensor readers. Such files are refused before VTK reads them.
void check_unique_array_names(const std::string& path, std::string_view header) {
    for (const std::string_view section : {"CellData", "PointData"}) {
        const std::string open = "<" + std::string(section), close = "</" + std::string(section) + ">";
        for (std::size_t begin = header.find(open); begin != std::string_view::npos; begin = header.find(open, begin + 1)) {
            const std::size_t end = std::min(header.find(close, begin), header.size());
            std::vector<std::string_view> names;
            for (std::size_t tag = header.find("<DataArray", begin); tag < end; tag = header.find("<DataArray", tag + 1)) {
                const std::string_view name = tag_attribute(header, tag, "Name");
                if (std::find(names.begin(), names.end(), name) != names.end())
                    throw IoError(path, 0, "two " + std::string(section) + " arrays named '" + std::string(name) + "'");
                names.push_back(name);
            }
        }
    }
}

/// The XML before the appended data (the whole file if that does not start
/// within the first MiB), for the checks that must run before VTK's reader.
std::string xml_header(const std::string& path) {
    const FileText head = read_file_head(path, 1 << 20);
    const std::size_t appended = head.view().find("<AppendedData");
    if (appended != std::string_view::npos) return std::string(head.view().substr(0, appended));
    if (file_size(path) <= head.view().size()) return std::string(head.view());
    return std::string(read_file(path).view());
}


/// `n` bytes of the file from byte `at` (fewer at its end).
std::string read_bytes(const std::string& path, std::uint64_t at, std::size_t n) {
    std::ifstream in(path, std::ios::in | std::ios::binary);
    std::string bytes(n, '\0');
    in.seekg(static_cast<std::streamoff>(at));
    in.read(bytes.data(), static_cast<std::streamsize>(n));
    bytes.resize(in ? n : static_cast<std::size_t>(std::max<std::streamsize>(in.gcount(), 0)));
    return bytes;
}

/// Where a DataArray's binary data starts, and how it is stored.
struct BinaryData {
    std::string_view inline_text;  ///< format="binary": the base64 text in the XML
    std::uint64_t file_position = 0;  ///< format="appended": the data's first byte in the file
    bool appended = false, base64 = true;
};

/// The header words of a compressed array: the block count, the block size,
/// the last block's size and one compressed size per block (VTK's XML
/// format), decoded whatever the storage; only the first three if the block
/// count is more than the file could hold. Empty if they cannot be read —
/// VTK's own reading then fails the same way.
std::vector<std::uint64_t> compression_header(const std::string& path, const BinaryData& data, int word, bool swap) {
    auto words_of = [&](const std::string& bytes, std::size_t count) {
        std::vector<std::uint64_t> out;
        for (std::size_t i = 0; i < count && (i + 1) * word <= bytes.size(); ++i) {
            unsigned char b[8] = {};
            std::memcpy(b, bytes.data() + i * word, word);
            if (swap) std::reverse(b, b + word);
            std::uint64_t v = 0;
            if (word == 4) { std::uint32_t v32; std::memcpy(&v32, b, 4); v = v32; }
            else std::memcpy(&v, b, 8);
            out.push_back(v);
        }
        return out;
    };
    // `bytes` header bytes, from the raw file or decoded from base64 (the
    // header is a base64 chunk of its own, so it decodes from its start).
    auto header_bytes = [&](std::size_t bytes) -> std::string {
        if (data.appended && !data.base64) return read_bytes(path, data.file_position, bytes);
        const std::size_t chars = 4 * ((bytes + 2) / 3);
        const std::string text = data.appended ? read_bytes(path, data.file_position, chars)
                                               : std::string(data.inline_text.substr(0, chars));
        std::string out(chars, '\0');
        out.resize(vtkBase64Utilities::DecodeSafely(reinterpret_cast<const unsigned char*>(text.data()), text.size(),
                                                    reinterpret_cast<unsigned char*>(out.data()), out.size()));
        return out;
    };
    const std::vector<std::uint64_t> first = words_of(header_bytes(3 * word), 3);
    if (first.size() != 3) return {};
    const std::uint64_t blocks = first[0];
    if (blocks > file_size(path) / static_cast<std::uint64_t>(word)) return first;
    std::vector<std::uint64_t> all = words_of(header_bytes((3 + blocks) * word), 3 + blocks);
    return all.size() == 3 + blocks ? all : std::vector<std::uint64_t>{};
}

/// VTK allocates every block of compressed data at the uncompressed size its
/// header announces before decompressing it (a corrupt header: 1.7 GB for a
/// 15-byte block). Each block's size must be one compression can reach from
/// its compressed size, and the compressed sizes must fit in the file.
void check_compression_headers(const std::string& path, std::string_view header) {
    const std::size_t root = header.find("<VTKFile");
    if (root == std::string_view::npos || tag_attribute(header, root, "compressor").empty()) return;
    const int word = tag_attribute(header, root, "header_type") == "UInt64" ? 8 : 4;
    const bool swap = tag_attribute(header, root, "byte_order") == "BigEndian";
    // The appended section: its encoding, and the byte after its '_' marker.
    const FileText head = read_file_head(path, 1 << 20);
    const std::size_t appended_tag = head.view().find("<AppendedData");
    bool appended_base64 = false;
    std::uint64_t appended_start = 0;
    if (appended_tag != std::string_view::npos) {
        appended_base64 = tag_attribute(head.view(), appended_tag, "encoding") == "base64";
        const std::size_t mark = head.view().find('_', appended_tag);
        if (mark == std::string_view::npos) return;  // VTK refuses it itself
        appended_start = mark + 1;
    }
    const std::uint64_t bytes = file_size(path);
    for (std::size_t tag = header.find("<DataArray"); tag != std::string_view::npos; tag = header.find("<DataArray", tag + 1)) {
        const std::string_view format = tag_attribute(header, tag, "format");
        BinaryData data;
        if (format == "binary") {
            const std::size_t open = header.find('>', tag);
            if (open == std::string_view::npos || header[open - 1] == '/') continue;
            const std::size_t text = header.find_first_not_of(" \t\r\n", open + 1);
            if (text == std::string_view::npos) continue;
            data.inline_text = header.substr(text, header.find('<', text) - text);
        } else if (format == "appended") {
            if (appended_tag == std::string_view::npos) continue;
            std::uint64_t offset = 0;
            const std::string_view text = tag_attribute(header, tag, "offset");
            if (std::from_chars(text.data(), text.data() + text.size(), offset).ec != std::errc()) continue;
            data.appended = true;
            data.base64 = appended_base64;
            data.file_position = appended_start + offset;
        } else {
            continue;  // ascii: no header
        }
        const std::vector<std::uint64_t> h = compression_header(path, data, word, swap);
        if (h.empty()) continue;
        const std::string name(tag_attribute(header, tag, "Name"));
        auto corrupt = [&](const std::string& why) {
            throw IoError(path, 0, "data array '" + name + "': corrupt compression header (" + why + ")");
        };
        const std::uint64_t blocks = h[0];
        if (h.size() != 3 + blocks) corrupt(std::to_string(blocks) + " blocks in a file of " + std::to_string(bytes) + " bytes");
        double compressed = 0;
        for (std::uint64_t b = 0; b < blocks; ++b) {
            const std::uint64_t size = (b + 1 == blocks && h[2] != 0) ? h[2] : h[1];
            compressed += static_cast<double>(h[3 + b]);
            // (A few hundred bytes of slack: short blocks compress less.)
            if (static_cast<double>(size) > kMaxCompressionRatio * static_cast<double>(h[3 + b]) + 512.0)
                corrupt("block " + std::to_string(b) + " of " + std::to_string(size) + " bytes from " +
                        std::to_string(h[3 + b]) + " compressed");
        }
        if (compressed > static_cast<double>(bytes)) corrupt("compressed sizes beyond the file's size");
    }
}


/// The decompressor a file's `compressor` attribute names, as VTK's reader
/// chooses it (nullptr: none or unknown; VTK then refuses the file itself).
vtkSmartPointer<vtkDataCompressor> compressor_named(const char* name) {
    if (!name) return nullptr;
    if (std::strcmp(name, "vtkZLibDataCompressor") == 0) return vtkSmartPointer<vtkZLibDataCompressor>::New();
    if (std::strcmp(name, "vtkLZ4DataCompressor") == 0) return vtkSmartPointer<vtkLZ4DataCompressor>::New();
    if (std::strcmp(name, "vtkLZMADataCompressor") == 0) return vtkSmartPointer<vtkLZMADataCompressor>::New();
    return nullptr;
}

/// The `Cells` DataArray named `name` of a Piece (nullptr if absent).
vtkXMLDataElement* cell_array(vtkXMLDataElement* piece, const char* name) {
    vtkXMLDataElement* cells = piece->FindNestedElementWithName("Cells");
    if (!cells) return nullptr;
    for (int i = 0; i < cells->GetNumberOfNestedElements(); ++i) {
        vtkXMLDataElement* a = cells->GetNestedElement(i);
        const char* n = a ? a->GetAttribute("Name") : nullptr;
        if (n && std::strcmp(n, name) == 0) return a;
    }
    return nullptr;
}

/// Word `index` of a DataArray in any of the formats (ascii, base64 binary,
/// raw or base64 appended, compressed or not), read with VTK's own parser
/// without reading the words before it where the format allows.
bool read_word(vtkXMLDataParser* parser, vtkXMLDataElement* array, vtkTypeUInt64 index, vtkTypeInt64& value) {
    int type = 0;
    if (!array->GetWordTypeAttribute("type", type)) return false;
    if (type != VTK_TYPE_INT32 && type != VTK_TYPE_INT64 && type != VTK_TYPE_UINT32 && type != VTK_TYPE_UINT64) {
        return false;  // VTK refuses other offset types itself
    }
    const char* format = array->GetAttribute("format");
    if (!format) return false;
    unsigned char word[8] = {};
    std::size_t read = 0;
    if (std::strcmp(format, "appended") == 0) {
        vtkTypeInt64 offset = 0;
        if (!array->GetScalarAttribute("offset", offset) || offset < 0) return false;
        read = parser->ReadAppendedData(offset, word, index, 1, type);
    } else if (std::strcmp(format, "binary") == 0 || std::strcmp(format, "ascii") == 0) {
        read = parser->ReadInlineData(array, std::strcmp(format, "ascii") == 0, word, index, 1, type);
    }
    if (read != 1) return false;
    switch (type) {
        case VTK_TYPE_INT32: { std::int32_t v; std::memcpy(&v, word, 4); value = v; break; }
        case VTK_TYPE_UINT32: { std::uint32_t v; std::memcpy(&v, word, 4); value = v; break; }
        case VTK_TYPE_UINT64: {
            std::uint64_t v;
            std::memcpy(&v, word, 8);
            value = v > static_cast<std::uint64_t>(INT64_MAX) ? INT64_MAX : static_cast<vtkTypeInt64>(v);
            break;
        }
        default: std::memcpy(&value, word, 8); break;
    }
    return true;
}

/// VTK 9.1's reader trusts the file's element structure: a DataArray
/// without a format, a Points array of two components, an unknown element
/// among the Cells arrays or appended data without its '_' marker made it
/// dereference null pointers, leak, or print errors of its own. Every
/// element it reads is therefore checked first, as VTK itself writes them;
/// `appended` says whether the file has an AppendedData section with its
/// marker.
class StructureCheck {
public:
    StructureCheck(const std::string& path, bool appended) : m_path(path), m_appended(appended) {}

    void grid(vtkXMLDataElement* root) {
        vtkXMLDataElement* grid = nullptr;
        for (int i = 0; i < root->GetNumberOfNestedElements(); ++i) {
            vtkXMLDataElement* e = root->GetNestedElement(i);
            if (is(e, "UnstructuredGrid")) {
                if (grid) fail("two UnstructuredGrid elements");
                grid = e;
            } else if (!is(e, "AppendedData")) {
                fail(std::string("unexpected element <") + e->GetName() + "> in <VTKFile>");
            }
        }
        if (!grid) fail("no <UnstructuredGrid> element");
        for (int i = 0; i < grid->GetNumberOfNestedElements(); ++i) {
            vtkXMLDataElement* e = grid->GetNestedElement(i);
            if (is(e, "Piece")) piece(e, i);
            else if (is(e, "FieldData")) arrays(e, "FieldData");
            else fail(std::string("unexpected element <") + e->GetName() + "> in <UnstructuredGrid>");
        }
    }

private:
    static bool is(vtkXMLDataElement* e, const char* name) { return e && e->GetName() && std::strcmp(e->GetName(), name) == 0; }

    [[noreturn]] void fail(const std::string& why) const { throw IoError(m_path, 0, "malformed VTU file: " + why); }

    void piece(vtkXMLDataElement* piece, int index) {
        const std::string where = "piece " + std::to_string(index);
        vtkTypeInt64 points = -1, cells = -1;
        if (!piece->GetScalarAttribute("NumberOfPoints", points) || points < 0) fail(where + ": no valid NumberOfPoints");
        if (!piece->GetScalarAttribute("NumberOfCells", cells) || cells < 0) fail(where + ": no valid NumberOfCells");
        int seen_points = 0, seen_cells = 0, seen_pd = 0, seen_cd = 0;
        for (int i = 0; i < piece->GetNumberOfNestedElements(); ++i) {
            vtkXMLDataElement* e = piece->GetNestedElement(i);
            if (is(e, "Points")) { ++seen_points; point_array(e, where); }
            else if (is(e, "Cells")) { ++seen_cells; cell_arrays(e, where); }
            else if (is(e, "PointData")) { ++seen_pd; arrays(e, where + " PointData"); }
            else if (is(e, "CellData")) { ++seen_cd; arrays(e, where + " CellData"); }
            else fail(where + ": unexpected element <" + e->GetName() + ">");
        }
        if (seen_points > 1 || seen_cells > 1 || seen_pd > 1 || seen_cd > 1) fail(where + ": a section appears twice");
        if (points > 0 && seen_points == 0) fail(where + ": no <Points>");
        if (cells > 0 && seen_cells == 0) fail(where + ": no <Cells>");
    }

    void point_array(vtkXMLDataElement* points, const std::string& where) {
        if (points->GetNumberOfNestedElements() != 1 || !is(points->GetNestedElement(0), "DataArray"))
            fail(where + ": <Points> must hold one DataArray");
        vtkXMLDataElement* a = points->GetNestedElement(0);
        data_array(a, where + " Points");
        int components = 0;
        if (!a->GetScalarAttribute("NumberOfComponents", components) || components != 3)
            fail(where + ": the Points array must have NumberOfComponents=\"3\"");
    }

    void cell_arrays(vtkXMLDataElement* cells, const std::string& where) {
        int connectivity = 0, offsets = 0, types = 0;
        for (int i = 0; i < cells->GetNumberOfNestedElements(); ++i) {
            vtkXMLDataElement* a = cells->GetNestedElement(i);
            if (!is(a, "DataArray")) fail(where + ": unexpected element <" + std::string(a->GetName()) + "> in <Cells>");
            data_array(a, where + " Cells");
            const char* name = a->GetAttribute("Name");
            const std::string n = name ? name : "";
            if (n == "connectivity") ++connectivity;
            else if (n == "offsets") ++offsets;
            else if (n == "types") ++types;
            else if (n != "faces" && n != "faceoffsets") fail(where + ": unexpected Cells array '" + n + "'");
        }
        if (connectivity != 1 || offsets != 1 || types != 1)
            fail(where + ": <Cells> must hold one each of the connectivity, offsets and types arrays");
    }

    void arrays(vtkXMLDataElement* section, const std::string& where) {
        for (int i = 0; i < section->GetNumberOfNestedElements(); ++i) {
            vtkXMLDataElement* a = section->GetNestedElement(i);
            if (!is(a, "DataArray") && !is(a, "Array"))
                fail(where + ": unexpected element <" + std::string(a->GetName()) + ">");
            if (!a->GetAttribute("Name")) fail(where + ": an array without a Name");
            data_array(a, where);
        }
    }

    void data_array(vtkXMLDataElement* a, const std::string& where) {
        const char* name = a->GetAttribute("Name");
        const std::string what = where + (name ? std::string(" array '") + name + "'" : std::string(" array"));
        int type = 0;
        const char* type_name = a->GetAttribute("type");
        if (!type_name || (std::strcmp(type_name, "String") != 0 && !a->GetWordTypeAttribute("type", type)))
            fail(what + ": no valid type");
        const char* format = a->GetAttribute("format");
        const std::string f = format ? format : "";
        if (f != "ascii" && f != "binary" && f != "appended") fail(what + ": format must be ascii, binary or appended");
        if (f == "appended") {
            vtkTypeInt64 offset = -1;
            if (!m_appended) fail(what + ": appended data, but no <AppendedData> section with its '_' marker");
            if (!a->GetScalarAttribute("offset", offset) || offset < 0) fail(what + ": no valid offset");
        }
        if (a->GetAttribute("NumberOfComponents")) {
            int components = 0;
            if (!a->GetScalarAttribute("NumberOfComponents", components) || components < 1)
                fail(what + ": NumberOfComponents must be a positive integer");
        }
    }

    const std::string& m_path;
    bool m_appended;
};

/// Whether the file has an AppendedData section whose data starts with the
/// '_' marker (after whitespace), as VTK requires.
bool has_appended_marker(const std::string& path, bool& section) {
    const FileText head = read_file_head(path, 1 << 20);
    const std::size_t tag = head.view().find("<AppendedData");
    section = tag != std::string_view::npos;
    if (!section) return false;
    const std::size_t close = head.view().find('>', tag);
    if (close == std::string_view::npos) return false;
    const std::size_t first = head.view().find_first_not_of(" \t\r\n", close + 1);
    return first != std::string_view::npos && head.view()[first] == '_';
}

/// VTK sizes a piece's connectivity array by the last value of its
/// `offsets` array before reading the connectivity: a corrupt last value
/// (1e18, or negative) became an allocation of up to 8e18 bytes. Each
/// connectivity entry takes at least one byte of the file (times the
/// compression ratio), which bounds that value. An offsets array that
/// cannot be read here is left to VTK, whose reading of it fails the same way.
void check_structure_and_offsets(const std::string& path) {
    std::ifstream stream(path, std::ios::in | std::ios::binary);
    if (!stream) throw IoError(path, 0, "cannot open the file");
    auto errors = vtkSmartPointer<VtkErrorCapture>::New();
    auto parser = vtkSmartPointer<vtkXMLDataParser>::New();
    errors->watch(parser);
    parser->SetStream(&stream);
    if (!parser->Parse()) throw IoError(path, 0, "unreadable VTU file: " + (errors->failed() ? errors->message() : std::string("malformed XML")));
    vtkXMLDataElement* root = parser->GetRootElement();
    if (!root) return;
    bool appended_section = false;
    const bool appended = has_appended_marker(path, appended_section);
    if (appended_section && !appended) throw IoError(path, 0, "malformed VTU file: <AppendedData> without its '_' marker");
    StructureCheck(path, appended).grid(root);
    const vtkSmartPointer<vtkDataCompressor> compressor = compressor_named(root->GetAttribute("compressor"));
    if (root->GetAttribute("compressor") && !compressor) return;  // VTK refuses an unknown compressor itself
    parser->SetCompressor(compressor);
    vtkXMLDataElement* grid = root->FindNestedElementWithName("UnstructuredGrid");
    if (!grid) return;
    const double capacity = static_cast<double>(file_size(path)) * (compressor ? kMaxCompressionRatio : 1.0);
    for (int p = 0; p < grid->GetNumberOfNestedElements(); ++p) {
        vtkXMLDataElement* piece = grid->GetNestedElement(p);
        if (!piece || std::strcmp(piece->GetName(), "Piece") != 0) continue;
        vtkTypeInt64 cells = 0;
        if (!piece->GetScalarAttribute("NumberOfCells", cells) || cells <= 0) continue;
        vtkXMLDataElement* offsets = cell_array(piece, "offsets");
        vtkTypeInt64 last = 0;
        if (!offsets || !read_word(parser, offsets, static_cast<vtkTypeUInt64>(cells - 1), last)) continue;
        if (last < 0 || static_cast<double>(last) > capacity) {
            throw IoError(path, 0,
                          "piece " + std::to_string(p) + ": the last cell offset, " + std::to_string(last) +
                              ", is " + (last < 0 ? "negative" : "more connectivity entries than the file can hold") +
                              " (corrupt file?)");
        }
    }
    parser->SetStream(nullptr);
}

}  // namespace

VtuLayout check_before_vtk_reads(const std::string& path) {
    check_complete(path);
    check_piece_sizes(path);
    const std::string header = xml_header(path);
    check_unique_array_names(path, header);
    check_compression_headers(path, header);
    check_structure_and_offsets(path);
    VtuLayout layout;
    for (std::size_t at = header.find("<Piece"); at != std::string::npos; at = header.find("<Piece", at + 1)) ++layout.pieces;
    return layout;
}

}  // namespace remesh::io
