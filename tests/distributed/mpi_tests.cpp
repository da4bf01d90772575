// remesh_mpi_tests: the distributed driver's library tests, run by ctest
// under mpirun with N = 1..4 ranks (tests/CMakeLists.txt). Each test runs on
// every rank; a check fails the test on the rank that saw it, and a test
// passes only if it passed on every rank. Rank 0 prints the results.
#include <remesh/distributed.hpp>
#include <remesh/mesh_check.hpp>
#include <remesh/mesh_io.hpp>
#include <remesh/mesh_quality.hpp>
#include <remesh/quality.hpp>

#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <array>
#include <cstdio>
#include <fstream>
#include <functional>
#include <map>
#include <numeric>
#include <string>
#include <tuple>
#include <vector>

using namespace remesh;

namespace {

int g_rank = 0, g_size = 1;
std::string g_data, g_tmp;
bool g_ok = true;

#define CHECK(cond)                                                                                  \
    do {                                                                                             \
        if (!(cond)) {                                                                               \
            std::printf("rank %d: %s:%d: CHECK(%s) failed\n", g_rank, __FILE__, __LINE__, #cond); \
            g_ok = false;                                                                            \
        }                                                                                            \
    } while (0)

// cube1k on rank 0 with every datum set, as a part with global ids.
MeshPart decorated_cube() {
    MeshPart part;
    if (g_rank != 0) return part;
    part.mesh = read_mesh(g_data + "/cube1k.node");
    const TetMesh m = TetMesh::from_data(part.mesh);
    part.mesh = m.to_data();  // every boundary face listed
    for (std::size_t i = 0; i < part.mesh.faces.size(); ++i) part.mesh.faces[i].marker = 1 + static_cast<int>(i % 3);
    part.mesh.tet_labels.resize(part.mesh.tets.size());
    for (std::size_t t = 0; t < part.mesh.tets.size(); ++t) part.mesh.tet_labels[t] = static_cast<int>(t % 5);
    part.mesh.point_markers.resize(part.mesh.points.size());
    part.fixed.resize(part.mesh.points.size());
    part.global_ids.resize(part.mesh.points.size());
    for (std::size_t v = 0; v < part.mesh.points.size(); ++v) {
        part.mesh.point_markers[v] = static_cast<int>(v % 7);
        part.fixed[v] = v % 11 == 0;
        part.global_ids[v] = static_cast<std::int64_t>(1000 + 3 * v);  // sparse ids are fine
    }
    return part;
}

// Everything a part says, independent of its numbering.
using TetKey = std::tuple<std::array<std::int64_t, 4>, int>;
struct Summary {
    std::vector<TetKey> tets;  // sorted gids (orientation aside), label
    std::map<std::int64_t, std::tuple<double, double, double, int, int>> vertices;
    std::map<std::array<std::int64_t, 3>, int> faces;
};

Summary summary(const MeshPart& p) {
    Summary s;
    for (std::size_t t = 0; t < p.mesh.tets.size(); ++t) {
        std::array<std::int64_t, 4> k{};
        for (int i = 0; i < 4; ++i) k[i] = p.global_ids[static_cast<std::size_t>(p.mesh.tets[t][i])];
        std::sort(k.begin(), k.end());
        s.tets.emplace_back(k, p.mesh.tet_labels.empty() ? 0 : p.mesh.tet_labels[t]);
    }
    std::sort(s.tets.begin(), s.tets.end());
    for (std::size_t v = 0; v < p.mesh.points.size(); ++v)
        s.vertices[p.global_ids[v]] = {p.mesh.points[v].x(), p.mesh.points[v].y(), p.mesh.points[v].z(),
                                       p.mesh.point_markers.empty() ? 0 : p.mesh.point_markers[v],
                                       p.fixed.empty() ? 0 : p.fixed[v]};
    for (const MarkedFace& f : p.mesh.faces) {
        std::array<std::int64_t, 3> k{};
        for (int i = 0; i < 3; ++i) k[i] = p.global_ids[static_cast<std::size_t>(f.v[i])];
        std::sort(k.begin(), k.end());
        s.faces[k] = f.marker;
    }
    return s;
}

void migration_round_trips_every_datum() {
    MeshPart part = decorated_cube();
    const Summary before = summary(part);
    // Scattered tet by tet (the worst case for interfaces), then back to rank 0.
    std::vector<int> spread(part.mesh.tets.size());
    for (std::size_t t = 0; t < spread.size(); ++t) spread[t] = static_cast<int>(t % static_cast<std::size_t>(g_size));
    migrate(MPI_COMM_WORLD, part, spread);
    long long tets = static_cast<long long>(part.mesh.tets.size()), total = 0,
              expected = static_cast<long long>(before.tets.size());
    MPI_Allreduce(&tets, &total, 1, MPI_LONG_LONG, MPI_SUM, MPI_COMM_WORLD);
    MPI_Bcast(&expected, 1, MPI_LONG_LONG, 0, MPI_COMM_WORLD);
    CHECK(total == expected);
    CHECK(tets == expected / g_size || tets == expected / g_size + 1);
    // Interfaces are symmetric: as many faces point to rank r from here as from r to here.
    std::vector<int> to(static_cast<std::size_t>(g_size), 0), from(static_cast<std::size_t>(g_size), 0);
    for (int r : part.interface_parts) ++to[static_cast<std::size_t>(r)];
    MPI_Alltoall(to.data(), 1, MPI_INT, from.data(), 1, MPI_INT, MPI_COMM_WORLD);
    CHECK(to == from);
    migrate(MPI_COMM_WORLD, part, std::vector<int>(part.mesh.tets.size(), 0));
    if (g_rank == 0) {
        const Summary after = summary(part);
        CHECK(after.tets == before.tets);
        CHECK(after.vertices == before.vertices);
        CHECK(after.faces == before.faces);
        CHECK(part.interface_faces.empty());
    } else {
        CHECK(part.mesh.tets.empty() && part.mesh.points.empty());
    }
}

// The whole driver on cube1k: a valid global mesh, the same for two runs.
void improvement_is_valid_and_deterministic() {
    std::vector<MeshData> runs;
    for (int run = 0; run < 2; ++run) {
        MeshPart part = read_distributed(MPI_COMM_WORLD, g_data + "/cube1k.node");
        DistributedOptions o;
        o.iterations = 2;
        o.improve.parallel.threads = run + 1;  // the output never depends on it
        const DistributedResult r = improve_distributed(MPI_COMM_WORLD, part, o);
        CHECK(r.rounds.size() >= 1);
        CHECK(r.after.min_dihedral_deg > r.before.min_dihedral_deg);
        const DistributedCheck c = check_distributed(MPI_COMM_WORLD, part);
        CHECK(c.ok());
        CHECK(c.tets == r.after.tets);
        if (g_size > 1) CHECK(c.interface_faces > 0);
        runs.push_back(gather_mesh(MPI_COMM_WORLD, part));
    }
    if (g_rank == 0) {
        CHECK(runs[0].points.size() == runs[1].points.size());
        CHECK(runs[0].tets == runs[1].tets);
        bool same = runs[0].points.size() == runs[1].points.size();
        for (std::size_t i = 0; same && i < runs[0].points.size(); ++i) same = runs[0].points[i] == runs[1].points[i];
        CHECK(same);
        const TetMesh m = TetMesh::from_data(runs[0]);
        CHECK(check_mesh(m).ok());
    }
}

// The gathered mesh's dihedral range (rank 0; zeros elsewhere).
std::pair<double, double> gathered_range(const MeshPart& part) {
    const MeshData whole = gather_mesh(MPI_COMM_WORLD, part);
    if (g_rank != 0) return {0, 0};
    const QualitySummary s = summarize_quality(TetMesh::from_data(whole), QualityOptions{});
    return {s.min_dihedral_deg, s.max_dihedral_deg};
}

// keep_best_round: the mesh returned is the best round's (worst quality
// first, ties within min_gain broken by the lower maximum angle), the same
// run as without it up to its end. min_gain = 1 makes every round tie on
// the worst quality (and stops after round 2), so the maximum angle decides.
void the_best_round_is_kept() {
    DistributedResult runs[2];
    std::pair<double, double> range[2];
    for (int keep = 0; keep < 2; ++keep) {
        MeshPart part = read_distributed(MPI_COMM_WORLD, g_data + "/cube1k.node");
        DistributedOptions o;
        o.iterations = 3;
        o.min_gain = 1;
        o.keep_best_round = keep == 1;
        runs[keep] = improve_distributed(MPI_COMM_WORLD, part, o);
        CHECK(check_distributed(MPI_COMM_WORLD, part).ok());
        range[keep] = gathered_range(part);
    }
    const DistributedResult &last = runs[0], &best = runs[1];
    CHECK(last.rounds.size() == 2);
    CHECK(best.rounds.size() == last.rounds.size());
    for (std::size_t i = 0; i < std::min(best.rounds.size(), last.rounds.size()); ++i)
        CHECK(best.rounds[i].after.max_dihedral_deg == last.rounds[i].after.max_dihedral_deg);
    CHECK(last.kept_round == static_cast<int>(last.rounds.size()));
    CHECK(best.kept_round >= 1 && best.kept_round <= static_cast<int>(best.rounds.size()));
    if (best.kept_round < 1 || best.kept_round > static_cast<int>(best.rounds.size())) return;
    const DistributedQuality& kept = best.rounds[static_cast<std::size_t>(best.kept_round - 1)].after;
    for (const DistributedRound& r : best.rounds) CHECK(kept.max_dihedral_deg <= r.after.max_dihedral_deg);
    CHECK(best.after.max_dihedral_deg == kept.max_dihedral_deg);
    CHECK(last.after.max_dihedral_deg == last.rounds.back().after.max_dihedral_deg);
    if (g_rank == 0) {
        // The returned meshes are the rounds' meshes.
        CHECK(std::abs(range[1].second - kept.max_dihedral_deg) < 1e-9);
        CHECK(std::abs(range[1].first - kept.min_dihedral_deg) < 1e-9);
        CHECK(std::abs(range[0].second - last.after.max_dihedral_deg) < 1e-9);
        std::printf("best round: round %d of %zu kept (maximum angles", best.kept_round, best.rounds.size());
        for (const DistributedRound& r : best.rounds) std::printf(" %.3f", r.after.max_dihedral_deg);
        std::printf(")\n");
    }
    // With nothing to improve every round ties, so round 1 stays the best:
    // its parts, copied before the second partition, come back whole.
    MeshPart part = read_distributed(MPI_COMM_WORLD, g_data + "/cube1k.node");
    DistributedOptions o;
    o.iterations = 3;
    o.min_gain = 0;  // every round runs
    o.improve.operations.smoothing = o.improve.operations.contraction = false;
    o.improve.operations.insertion = o.improve.operations.boundary_insertion = false;
    o.improve.operations.set_topological(false);
    const DistributedResult r = improve_distributed(MPI_COMM_WORLD, part, o);
    CHECK(r.rounds.size() == 3);
    CHECK(r.kept_round == 1);
    const DistributedCheck c = check_distributed(MPI_COMM_WORLD, part);
    CHECK(c.ok());
    if (g_size > 1) CHECK(c.interface_faces == static_cast<long>(r.rounds[0].interface_faces));
    CHECK(static_cast<long>(part.mesh.tets.size()) == r.rounds[0].rank_tets[static_cast<std::size_t>(g_rank)]);
    const MeshData out = gather_mesh(MPI_COMM_WORLD, part);
    if (g_rank == 0) {  // the input mesh, untouched
        const MeshData in = read_mesh(g_data + "/cube1k.node");
        CHECK(out.tets.size() == in.tets.size());
        CHECK(out.points.size() == in.points.size());
        std::vector<std::array<double, 3>> a, b;
        for (const Vec3& p : in.points) a.push_back({p.x(), p.y(), p.z()});
        for (const Vec3& p : out.points) b.push_back({p.x(), p.y(), p.z()});
        std::sort(a.begin(), a.end());
        std::sort(b.begin(), b.end());
        CHECK(a == b);
    }
}

// An angle goal asks a part about its tets away from the interfaces (the
// next round's band): improve_part meets it there and says "goal met" while
// tets at the frozen interface may still miss it.
void a_part_meets_the_goal_away_from_its_interfaces() {
    MeshPart part = read_distributed(MPI_COMM_WORLD, g_data + "/cube1k.node");
    DistributedOptions cut;  // partitioned parts with their interfaces, unchanged
    cut.iterations = 1;
    cut.improve.operations.smoothing = cut.improve.operations.contraction = false;
    cut.improve.operations.insertion = cut.improve.operations.boundary_insertion = false;
    cut.improve.operations.set_topological(false);
    improve_distributed(MPI_COMM_WORLD, part, cut);
    ImproveOptions o;
    o.min_angle_goal = 30;
    o.max_angle_goal = 130;
    const ImproveResult r = improve_part(part, o);
    CHECK(r.status == ImproveStatus::goal_met);
    std::vector<std::uint8_t> at_interface(part.mesh.points.size(), 0);
    for (const auto& f : part.interface_faces)
        for (VertexId v : f) at_interface[static_cast<std::size_t>(v)] = 1;
    long missing_inside = 0, missing_at_interface = 0;
    for (const TetVertices& t : part.mesh.tets) {
        const auto& p = part.mesh.points;
        const auto a = dihedral_angles(p[static_cast<std::size_t>(t[0])], p[static_cast<std::size_t>(t[1])],
                                       p[static_cast<std::size_t>(t[2])], p[static_cast<std::size_t>(t[3])]);
        const auto [lo, hi] = std::minmax_element(a.begin(), a.end());
        if (*lo * 180 / M_PI >= 30 && *hi * 180 / M_PI <= 130) continue;
        const bool at = std::any_of(t.begin(), t.end(), [&](VertexId v) { return at_interface[static_cast<std::size_t>(v)] != 0; });
        (at ? missing_at_interface : missing_inside)++;
    }
    CHECK(missing_inside == 0);
    long total = 0, mine = missing_at_interface;
    MPI_Allreduce(&mine, &total, 1, MPI_LONG, MPI_SUM, MPI_COMM_WORLD);
    // The exemption mattered: without it the goal could not be met. (The
    // exempt tets are still worked on; at N = 2 that gets all of cube1k's
    // band to the goal, at N = 3 and 4 some of it stays pinned.)
    if (g_size > 2) CHECK(total > 0);
    if (g_rank == 0) std::printf("goal away from interfaces: %ld tets at interfaces miss it\n", total);
}

// .pvtu out and back in: the same mesh, one piece per rank.
void pvtu_round_trip() {
    MeshPart part = read_distributed(MPI_COMM_WORLD, g_data + "/cube1k.node");
    DistributedOptions o;  // partitioned parts (the scattered blocks may pinch along edges)
    o.iterations = 1;
    o.improve.operations.insertion = false;
    improve_distributed(MPI_COMM_WORLD, part, o);
    const std::string path = g_tmp + "/round_trip.pvtu";
    write_distributed(MPI_COMM_WORLD, path, part);
    MeshPart back = read_distributed(MPI_COMM_WORLD, path);
    const DistributedCheck a = check_distributed(MPI_COMM_WORLD, part), b = check_distributed(MPI_COMM_WORLD, back);
    CHECK(a.ok());
    CHECK(b.ok());
    for (const std::string& p : b.problems) std::printf("rank %d: %s\n", g_rank, p.c_str());
    CHECK(a.tets == b.tets && a.vertices == b.vertices && a.boundary_faces == b.boundary_faces);
    CHECK(a.volume == b.volume || std::abs(a.volume - b.volume) <= 1e-14 * std::abs(a.volume));
}

// Every rank throws the same error, whichever rank failed.
std::string error_on_every_rank(const std::function<void()>& f) {
    std::string message;
    try {
        f();
        message = "(no error)";
    } catch (const DistributedError& e) {
        message = e.what();
    }
    // The same message everywhere: compare with rank 0's.
    int length = static_cast<int>(message.size());
    MPI_Bcast(&length, 1, MPI_INT, 0, MPI_COMM_WORLD);
    std::string root(static_cast<std::size_t>(length), ' ');
    if (g_rank == 0) root = message;
    MPI_Bcast(root.data(), length, MPI_CHAR, 0, MPI_COMM_WORLD);
    CHECK(message == root);
    return message;
}

void a_bad_piece_on_one_rank_fails_every_rank() {
    // Rank N-1's piece is a malformed VTU; the others are fine.
    const std::string path = g_tmp + "/bad.pvtu";
    if (g_rank == 0) {
        MeshData good = read_mesh(g_data + "/cube1k.node");
        std::ofstream x(path);
        x << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PUnstructuredGrid\"><PUnstructuredGrid>\n";
        for (int r = 0; r < g_size; ++r) {
            const std::string piece = "bad_" + std::to_string(r) + ".vtu";
            if (r == g_size - 1) {
                std::ofstream(g_tmp + "/" + piece) << "<VTKFile type=\"UnstructuredGrid\"><broken";
            } else {
                write_mesh(g_tmp + "/" + piece, good);
            }
            x << "<Piece Source=\"" << piece << "\"/>\n";
        }
        x << "</PUnstructuredGrid></VTKFile>\n";
    }
    MPI_Barrier(MPI_COMM_WORLD);
    const std::string m = error_on_every_rank([&] { read_distributed(MPI_COMM_WORLD, path); });
    CHECK(m.find("rank " + std::to_string(g_size - 1) + ": ") == 0);
    CHECK(m.find("bad_" + std::to_string(g_size - 1) + ".vtu") != std::string::npos);
    const std::string missing = error_on_every_rank([&] { read_distributed(MPI_COMM_WORLD, g_tmp + "/none.node"); });
    CHECK(missing.find("rank 0: ") == 0);
}

void a_bad_option_fails_every_rank() {
    MeshPart part = read_distributed(MPI_COMM_WORLD, g_data + "/cube1k.node");
    DistributedOptions o;
    o.iterations = 0;
    const std::string m = error_on_every_rank([&] { improve_distributed(MPI_COMM_WORLD, part, o); });
    CHECK(m.find("iterations") != std::string::npos);
}

}  // namespace

int main(int argc, char** argv) {
    int provided = 0;
    MPI_Init_thread(&argc, &argv, MPI_THREAD_MULTIPLE, &provided);
    MPI_Comm_rank(MPI_COMM_WORLD, &g_rank);
    MPI_Comm_size(MPI_COMM_WORLD, &g_size);
    if (argc < 3) {
        if (g_rank == 0) std::fprintf(stderr, "usage: remesh_mpi_tests DATA_DIR TMP_DIR\n");
        MPI_Finalize();
        return 2;
    }
    g_data = argv[1];
    g_tmp = argv[2];
    const std::vector<std::pair<const char*, void (*)()>> tests = {
        {"migration round-trips every datum", migration_round_trips_every_datum},
        {"improvement is valid and deterministic", improvement_is_valid_and_deterministic},
        {"the best round is kept", the_best_round_is_kept},
        {"a part meets the goal away from its interfaces", a_part_meets_the_goal_away_from_its_interfaces},
        {"pvtu round trip", pvtu_round_trip},
        {"a bad piece on one rank fails every rank", a_bad_piece_on_one_rank_fails_every_rank},
        {"a bad option fails every rank", a_bad_option_fails_every_rank},
    };
    int passed = 0, failed = 0;
    for (const auto& [name, test] : tests) {
        g_ok = true;
        try {
            test();
        } catch (const std::exception& e) {
            std::printf("rank %d: %s: exception: %s\n", g_rank, name, e.what());
            g_ok = false;
        }
        int ok = g_ok ? 1 : 0, all = 0;
        MPI_Allreduce(&ok, &all, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
        if (g_rank == 0) std::printf("%s: %s (%d ranks)\n", all ? "PASS" : "FAIL", name, g_size);
        (all ? passed : failed)++;
    }
    if (g_rank == 0) std::printf("%d passed, %d failed\n", passed, failed);
    MPI_Finalize();
    return failed ? 1 : 0;
}
