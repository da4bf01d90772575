#include "cli.hpp"
#include "interrupt.hpp"

#include <remesh/error.hpp>

#include <iostream>
#include <new>

namespace remesh::cli {

void add_threads_option(CLI::App* sub, int& threads) {
    sub->add_option("--threads", threads,
                    "Threads for whole-mesh work (0 = all cores, or OMP_NUM_THREADS); the output is the same for any count")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
}

void check_angle_flags(double min_angle, double max_angle) {
    if (!(min_angle >= 0 && min_angle < 70.5))
        throw OptionError("--min-angle must be in [0, 70.5) degrees, got " + std::to_string(min_angle));
    if (!(max_angle > 70.5 && max_angle <= 180))
        throw OptionError("--max-angle must be in (70.5, 180] degrees, got " + std::to_string(max_angle));
}

void add_passes_option(CLI::App* sub, std::string& passes, const std::string& what) {
    sub->add_option("--passes", passes,
                    "How " + what + " run: speculative = deterministic speculative rounds on all threads (another "
                    "hill-climbing path than sequential; same output for any --threads), sequential, or auto = "
                    "speculative from 100000 tets")
        ->check(CLI::IsMember({"auto", "sequential", "speculative"}))
        ->capture_default_str();
}

void add_boundary_options(CLI::App* sub, std::string& boundary, double& hausdorff, bool& hausdorff_abs,
                          double& feature_angle, const std::string& reference) {
    sub->add_option("--boundary", boundary, "Boundary vertices: fixed|constrained|quadric|hausdorff")->capture_default_str();
    sub->add_option("--hausdorff", hausdorff,
                    "With --boundary hausdorff: the surface stays within this distance of " + reference +
                        ", both ways; a fraction of that surface's bounding-box diagonal (0 = the constrained mode)")
        ->capture_default_str();
    sub->add_flag("--hausdorff-abs", hausdorff_abs, "--hausdorff is a length, not a fraction of the diagonal");
    sub->add_option("--feature-angle", feature_angle,
                    "With --boundary hausdorff: boundary edges whose faces fold by more than this (degrees) are kept "
                    "as features")
        ->capture_default_str();
}

PassScheduling pass_scheduling(const std::string& passes) { return parse_pass_scheduling(passes); }

int guarded(const std::function<int()>& fn) {
    try {
        return fn();
    } catch (const remesh::IoError& e) {
        std::cerr << "remesh: error: " << e.what() << "\n";
        return kBadInput;
    } catch (const remesh::InvalidMeshError& e) {
        std::cerr << "remesh: error: invalid mesh: " << e.what() << "\n";
        return kBadInput;
    } catch (const remesh::OptionError& e) {
        std::cerr << "remesh: error: " << e.what() << "\n";
        return kBadInput;
    } catch (const Interrupted& e) {
        std::cerr << "remesh: " << e.what() << "\n";
        return 128 + e.signal();
    } catch (const std::bad_alloc&) {
        std::cerr << "remesh: error: out of memory\n";
        return kInternal;
    } catch (const std::exception& e) {
        std::cerr << "remesh: internal error: " << e.what() << "\n";
        return kInternal;
    }
}

}  // namespace remesh::cli
