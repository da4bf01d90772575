#pragma once
/// @file path.hpp
/// @brief Piecewise-linear keyframe curves for moving planes and prescribed
/// vertices.

#include <Eigen/Core>

#include <vector>

namespace elastic_sim {

/// @brief A piecewise-linear function of time given by keyframes (t_i, y_i),
/// t strictly increasing; constant before the first and after the last key.
/// An empty curve evaluates to zero.
template <int N>
struct Keyframes {
    using Value = Eigen::Matrix<double, N, 1>;
    std::vector<double> times;
    std::vector<Value> values;

    /// @brief Value at time t.
    Value at(double t) const {
        if (times.empty()) return Value::Zero();
        if (t <= times.front()) return values.front();
        if (t >= times.back()) return values.back();
        std::size_t i = 1;
        while (times[i] < t) ++i;
        const double s = (t - times[i - 1]) / (times[i] - times[i - 1]);
        return (1.0 - s) * values[i - 1] + s * values[i];
    }
    /// @brief A constant curve.
    static Keyframes constant(const Value& v) { return Keyframes{{0.0}, {v}}; }
};

using Keyframes1 = Keyframes<1>;
using Keyframes3 = Keyframes<3>;

}  // namespace elastic_sim
