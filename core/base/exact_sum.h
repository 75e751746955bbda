// Sums that do not depend on the order of their terms: a double and the running sum of the
// exact rounding errors of its additions (Knuth's TwoSum, The Art of Computer Programming
// vol. 2, 4.2.2, Theorem B), so sum + error is the correctly rounded total of the terms whatever
// order or grouping added them (short of the error term's own rounding, some 1e-32 relative).
#pragma once

namespace pivol {

// sum += v, with the addition's exact rounding error added to err.
inline void add_exactly(double& sum, double& err, double v) {
    const double s = sum + v, b = s - sum;
    err += (sum - (s - b)) + (v - b);
    sum = s;
}

}  // namespace pivol
