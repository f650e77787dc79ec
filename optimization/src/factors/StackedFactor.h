#pragma once

#include <ceres/cost_function.h>

#include <memory>
#include <vector>

namespace stplan::optimization
{
/** \brief Several factors evaluated as one Ceres residual block: their residuals stacked in the order they were
    added, on parameter blocks that each hold one or more of the factors' own blocks side by side.

    The back end's support state xi_i = (p_i, v_i) is one 4-vector; a factor on p_i reads it at offset 0 and one on
    v_i at offset 2. Stacking every factor on xi_i (and every factor of the motion xi_{i-1} -> xi_i) into one block
    leaves the cost and its derivatives unchanged and cuts Ceres's per-block bookkeeping, which dominated the solve
    with one block per factor and per 2-vector.

    It remembers its last evaluation: Ceres's trust-region minimizer with parameter bounds evaluates each accepted
    point three times (the projected line search's trial at step 1, the candidate's cost, then its Jacobian), and
    the repeats are answered from memory when the parameters are bit for bit the same. Ceres never evaluates one
    residual block from two threads at once, which is all this needs; a caller that does must not share the
    object between threads. */
class StackedFactor final : public ceres::CostFunction
{
public:
    /** \brief Where one of a factor's parameter blocks lives: in which stacked block, from which coordinate. */
    struct Input
    {
        int block;
        int offset;
    };

    /** \brief A stacked factor on parameter blocks of these sizes, without residuals yet; remember: whether to
        answer a repeated evaluation from memory (for Ceres's minimizer; see the class comment). */
    explicit StackedFactor(const std::vector<int> &blockSizes, bool remember = true);
    ~StackedFactor() override;

    /** \brief Appends factor's residuals (the stacked factor owns it); inputs[j] places its j-th parameter block,
        which must fit inside the named block. Throws stplan::world::Exception on a misplaced input. */
    void add(ceres::CostFunction *factor, const std::vector<Input> &inputs);

    /** \brief The number of factors stacked so far. */
    std::size_t size() const { return parts_.size(); }

    bool Evaluate(double const *const *parameters, double *residuals, double **jacobians) const override;

private:
    /** The last successful evaluation: its parameters (all blocks, in order), residuals, and the Jacobian blocks
        that were asked for. */
    struct Memo
    {
        bool valid{false};
        std::vector<double> parameters;
        std::vector<double> residuals;
        std::vector<std::vector<double>> jacobians;
        std::vector<bool> hasJacobian;
    };

    bool evaluateParts(double const *const *parameters, double *residuals, double **jacobians) const;

    struct Part
    {
        std::unique_ptr<ceres::CostFunction> factor;
        std::vector<Input> inputs;
        int row;
    };
    std::vector<Part> parts_;
    bool remember_;
    mutable Memo memo_;
};
}  // namespace stplan::optimization
