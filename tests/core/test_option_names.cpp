// The option values the CLI and the Python module share: boundary modes and
// pass scheduling by name (boundary.hpp, parallel.hpp).
#include <catch2/catch.hpp>

#include <remesh/boundary.hpp>
#include <remesh/error.hpp>
#include <remesh/parallel.hpp>

#include <string>

using namespace remesh;

TEST_CASE("boundary mode names parse and round-trip", "[core]") {
    for (BoundaryMode m : {BoundaryMode::fixed, BoundaryMode::constrained, BoundaryMode::quadric})
        CHECK(parse_boundary_mode(boundary_mode_name(m)) == m);
    CHECK(std::string(boundary_mode_name(BoundaryMode::constrained)) == "constrained");
    try {
        parse_boundary_mode("free");
        FAIL("no error");
    } catch (const OptionError& e) {
        const std::string what = e.what();
        CHECK(what.find("'free'") != std::string::npos);
        CHECK(what.find("fixed, constrained, quadric") != std::string::npos);
    }
    CHECK_THROWS_AS(parse_boundary_mode("Fixed"), OptionError);  // the exact lower-case value only
}

TEST_CASE("pass scheduling names parse and round-trip", "[core]") {
    for (PassScheduling s : {PassScheduling::automatic, PassScheduling::sequential, PassScheduling::speculative})
        CHECK(parse_pass_scheduling(pass_scheduling_name(s)) == s);
    CHECK(parse_pass_scheduling("auto") == PassScheduling::automatic);
    CHECK_THROWS_WITH(parse_pass_scheduling("parallel"),
                      Catch::Contains("'parallel'") && Catch::Contains("auto, sequential, speculative"));
}
