// The checks run before VTK reads a .vtu (sizes, offsets, compression
// headers) must accept every file VTK itself writes: each data mode,
// encoding, compressor, header width and byte order.
#include <catch2/catch.hpp>

#include "support/test_support.hpp"

#include <remesh/mesh_io.hpp>

#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <string>

using namespace remesh;
namespace fs = std::filesystem;

namespace {

struct Encoding {
    std::string name;
    int data_mode;  // vtkXMLWriter::Ascii, Binary, Appended
    bool base64_appended;
    int compressor;  // vtkXMLWriter::NONE, ZLIB, LZ4, LZMA
    bool uint64_header, big_endian;
};

std::vector<Encoding> encodings() {
    std::vector<Encoding> out;
    const std::pair<const char*, int> compressors[] = {{"none", vtkXMLWriter::NONE},
                                                       {"zlib", vtkXMLWriter::ZLIB},
                                                       {"lz4", vtkXMLWriter::LZ4},
                                                       {"lzma", vtkXMLWriter::LZMA}};
    out.push_back({"ascii", vtkXMLWriter::Ascii, false, vtkXMLWriter::NONE, false, false});
    for (const auto& [cname, c] : compressors) {
        for (const bool wide : {false, true}) {
            const std::string w = wide ? "-uint64" : "-uint32";
            out.push_back({std::string("binary-") + cname + w, vtkXMLWriter::Binary, false, c, wide, false});
            out.push_back({std::string("appended-raw-") + cname + w, vtkXMLWriter::Appended, false, c, wide, false});
            out.push_back({std::string("appended-base64-") + cname + w, vtkXMLWriter::Appended, true, c, wide, false});
        }
        out.push_back({std::string("appended-raw-bigendian-") + cname, vtkXMLWriter::Appended, false, c, false, true});
    }
    return out;
}

}  // namespace

TEST_CASE("VTU: every encoding VTK writes reads back exactly", "[io]") {
    const MeshData original = read_mesh(test::data_path("cube1k.node"));
    const fs::path dir = fs::temp_directory_path() / ("remesh_vtu_enc_" + std::to_string(std::random_device{}()));
    fs::create_directories(dir);
    const std::string plain = (dir / "plain.vtu").string();
    write_mesh(plain, original);
    auto reader = vtkSmartPointer<vtkXMLUnstructuredGridReader>::New();
    reader->SetFileName(plain.c_str());
    reader->Update();
    for (const Encoding& e : encodings()) {
        SECTION(e.name) {
            const std::string path = (dir / (e.name + ".vtu")).string();
            auto writer = vtkSmartPointer<vtkXMLUnstructuredGridWriter>::New();
            writer->SetInputData(reader->GetOutput());
            writer->SetFileName(path.c_str());
            writer->SetDataMode(e.data_mode);
            writer->SetEncodeAppendedData(e.base64_appended);
            writer->SetCompressorType(e.compressor);
            writer->SetBlockSize(1024);  // several compressed blocks per array
            if (e.uint64_header) writer->SetHeaderTypeToUInt64(); else writer->SetHeaderTypeToUInt32();
            if (e.big_endian) writer->SetByteOrderToBigEndian(); else writer->SetByteOrderToLittleEndian();
            REQUIRE(writer->Write() == 1);
            const MeshData back = read_mesh(path);
            CHECK(back.points == original.points);
            CHECK(back.tets == original.tets);
            CHECK(back.faces.size() == original.faces.size());
        }
    }
    std::error_code ec;
    fs::remove_all(dir, ec);
}

TEST_CASE("VTU: the pieces of a file share their coincident points", "[io]") {
    // Two pieces of one tet each, on either side of the face (1, 2, 3);
    // each piece lists its own copies of the face's points, as VTK writes them.
    auto piece = [](const char* points) {
        return std::string("<Piece NumberOfPoints=\"4\" NumberOfCells=\"1\"><Points>"
                           "<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">") +
               points +
               "</DataArray></Points><Cells>"
               "<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">0 1 2 3</DataArray>"
               "<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">4</DataArray>"
               "<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">10</DataArray></Cells></Piece>";
    };
    const fs::path path = fs::temp_directory_path() / ("remesh_pieces_" + std::to_string(std::random_device{}()) + ".vtu");
    {
        std::ofstream out(path);
        out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\"><UnstructuredGrid>"
            << piece("0 0 0  1 0 0  0 1 0  0 0 1") << piece("1 1 1  1 0 0  0 1 0  0 0 1")
            << "</UnstructuredGrid></VTKFile>\n";
    }
    const MeshData m = read_mesh(path.string());
    fs::remove(path);
    REQUIRE(m.points.size() == 5);
    REQUIRE(m.tets.size() == 2);
    CHECK(m.tets[0] == TetVertices{0, 1, 2, 3});
    CHECK(m.tets[1] == TetVertices{4, 1, 2, 3});
}
