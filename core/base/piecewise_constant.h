// Piecewise-constant distributions over cells, sampled by inverting their cdf (pbrt-v4's
// PiecewiseConstant1D/2D, with cells instead of a continuous domain): what importance-samples
// a tabulated function such as an environment map (core/scene/environment.h).
#pragma once
#include <vector>

#include "core/base/math.h"

namespace pivol {

// A distribution over n cells with probabilities proportional to non-negative weights; all
// weights zero gives the uniform distribution, so that sampling stays defined.
class PiecewiseConstant1D {
public:
    explicit PiecewiseConstant1D(const std::vector<double>& weights);
    struct Sample {
        int index;           // the cell chosen
        double probability;  // of that cell
        double remapped;     // where u fell inside the cell, rescaled to [0, 1): a fresh uniform number
    };
    Sample sample(double u) const;
    double probability(int index) const { return m_cdf[index + 1] - m_cdf[index]; }
    double total() const { return m_total; }  // the sum of the weights
    int size() const { return int(m_cdf.size()) - 1; }

private:
    std::vector<double> m_cdf;  // size + 1 entries, from 0 to 1
    double m_total;
};

// A distribution over the cells of a rows x columns table (weights row by row): a marginal over
// the rows, proportional to the rows' sums, and one conditional distribution per row.
class PiecewiseConstant2D {
public:
    PiecewiseConstant2D(const std::vector<double>& weights, int columns, int rows);
    struct Sample {
        int column, row;
        double probability;  // of the cell
        Vec2 remapped;       // the position inside the cell, (column, row) order, each in [0, 1)
    };
    Sample sample(const Vec2& u) const;  // u.x picks the column, u.y the row
    double probability(int column, int row) const {
        return m_marginal.probability(row) * m_conditional[row].probability(column);
    }

private:
    std::vector<PiecewiseConstant1D> m_conditional;
    PiecewiseConstant1D m_marginal;
};

}  // namespace pivol
