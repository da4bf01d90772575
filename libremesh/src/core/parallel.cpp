// Thread control (parallel.hpp): resolve a requested thread count without
// touching OpenMP's global state.
#include <remesh/parallel.hpp>

#include "core/spec_text.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace remesh {

int resolve_threads(int requested) {
#ifdef _OPENMP
    if (requested > 0) return requested;
    const int n = omp_get_max_threads();
    return n > 0 ? n : 1;
#else
    (void)requested;
    return 1;
#endif
}

bool openmp_enabled() {
#ifdef _OPENMP
    return true;
#else
    return false;
#endif
}

const char* pass_scheduling_name(PassScheduling s) {
    switch (s) {
        case PassScheduling::automatic: return "auto";
        case PassScheduling::sequential: return "sequential";
        case PassScheduling::speculative: return "speculative";
    }
    return "?";
}

PassScheduling parse_pass_scheduling(const std::string& name) {
    static constexpr PassScheduling all[] = {PassScheduling::automatic, PassScheduling::sequential,
                                             PassScheduling::speculative};
    return spec::choice(name, all, pass_scheduling_name, "pass scheduling");
}

}  // namespace remesh
