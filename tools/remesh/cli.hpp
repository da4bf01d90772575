#pragma once
// Shared pieces of the remesh command. The CLI is a thin shell: parse
// options, call the library, print, map exceptions to exit codes.
#include <CLI/CLI.hpp>

#include <remesh/error.hpp>
#include <remesh/parallel.hpp>

#include <functional>
#include <string>

namespace remesh::cli {

/// Exit codes: 0 success, 1 internal error, 2 bad input or options.
/// 3: the run finished and wrote everything, but a written result holds an
/// inverted tet (deform: a frame whose step could not be repaired).
enum ExitCode { kOk = 0, kInternal = 1, kBadInput = 2, kInvertedResult = 3 };

/// A subcommand: registered on the app, run when selected.
struct Command {
    CLI::App* app = nullptr;
    std::function<int()> run;
};

Command register_quality(CLI::App& app);
Command register_convert(CLI::App& app);
Command register_improve(CLI::App& app);
Command register_deform(CLI::App& app);

/// Adds --threads N to a subcommand: threads of the library's whole-mesh
/// loops (0, the default, = all cores, or OMP_NUM_THREADS when set). The
/// output never depends on it.
void add_threads_option(CLI::App* sub, int& threads);

/// Checks --min-angle/--max-angle (degrees): the library would reject the
/// same values, but in the words of its options rather than of the flags.
void check_angle_flags(double min_angle, double max_angle);

/// Adds --passes auto|sequential|speculative (PassScheduling, remesh/parallel.hpp):
/// how the subcommand's local passes visit their candidates; `what` names them.
void add_passes_option(CLI::App* sub, std::string& passes, const std::string& what);
/// Adds --boundary fixed|constrained|quadric|hausdorff and the hausdorff
/// mode's --hausdorff, --hausdorff-abs and --feature-angle; `reference`
/// says which surface the bound is measured from.
void add_boundary_options(CLI::App* sub, std::string& boundary, double& hausdorff, bool& hausdorff_abs,
                          double& feature_angle, const std::string& reference);
/// The PassScheduling of a --passes value (one add_passes_option accepted).
PassScheduling pass_scheduling(const std::string& passes);

/// Runs f; an OptionError from the library (in the words of its options)
/// comes out prefixed with the flag it came from.
template <class F>
auto with_flag(const std::string& flag, F&& f) {
    try {
        return f();
    } catch (const OptionError& e) {
        throw OptionError(flag + ": " + e.what());
    }
}

/// Runs fn, turning library exceptions into one "remesh: error: ..." line on
/// stderr and the matching exit code.
int guarded(const std::function<int()>& fn);

}  // namespace remesh::cli
