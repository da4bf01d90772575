#pragma once
// Checks of transfer maps shared by the dynamic tests.
#include <catch2/catch.hpp>

#include <cstdint>
#include <vector>

namespace remesh::test {

/// Every row of a compressed-row map (offsets, weights) sums to one.
inline void require_rows_sum_to_one(const std::vector<std::int32_t>& offsets, const std::vector<double>& weights) {
    for (size_t r = 0; r + 1 < offsets.size(); ++r) {
        double sum = 0.0;
        for (int e = offsets[r]; e < offsets[r + 1]; ++e) sum += weights[e];
        REQUIRE(sum == Approx(1.0).epsilon(1e-12));
    }
}

}  // namespace remesh::test
