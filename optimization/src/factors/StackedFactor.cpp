#include "factors/StackedFactor.h"

#include <algorithm>
#include <array>
#include <string>

#include "stplan/world/Exception.h"

namespace stplan::optimization
{
namespace
{
/** The largest stacked factor's parameter block count, and one factor's largest Jacobian block (residuals x size). */
constexpr std::size_t MAX_INPUTS = 4;
constexpr std::size_t MAX_JACOBIAN = 16;
}  // namespace

StackedFactor::StackedFactor(const std::vector<int> &blockSizes, bool remember) : remember_(remember)
{
    for (const int size : blockSizes)
        mutable_parameter_block_sizes()->push_back(size);
    set_num_residuals(0);
}

StackedFactor::~StackedFactor() = default;

void StackedFactor::add(ceres::CostFunction *factor, const std::vector<Input> &inputs)
{
    std::unique_ptr<ceres::CostFunction> owned(factor);
    const auto &sizes = factor->parameter_block_sizes();
    const auto &blocks = parameter_block_sizes();
    if (inputs.size() != sizes.size() || sizes.size() > MAX_INPUTS)
        throw world::Exception("StackedFactor: one input per parameter block of the factor, at most 4, is needed");
    for (std::size_t j = 0; j < inputs.size(); ++j)
    {
        const Input &in = inputs[j];
        if (in.block < 0 || in.block >= static_cast<int>(blocks.size()) || in.offset < 0 ||
            in.offset + sizes[j] > blocks[in.block] ||
            static_cast<std::size_t>(factor->num_residuals() * sizes[j]) > MAX_JACOBIAN)
            throw world::Exception("StackedFactor: input " + std::to_string(j) + " does not fit its parameter block");
    }
    parts_.push_back({std::move(owned), inputs, num_residuals()});
    set_num_residuals(num_residuals() + factor->num_residuals());
    memo_ = Memo();
}

bool StackedFactor::Evaluate(double const *const *parameters, double *residuals, double **jacobians) const
{
    if (!remember_)
        return evaluateParts(parameters, residuals, jacobians);
    const auto &blocks = parameter_block_sizes();
    const auto m = static_cast<std::size_t>(num_residuals());
    if (memo_.parameters.empty())
    {
        std::size_t total = 0;
        for (const int size : blocks)
            total += static_cast<std::size_t>(size);
        memo_.parameters.resize(total);
        memo_.residuals.resize(m);
        memo_.jacobians.resize(blocks.size());
        memo_.hasJacobian.assign(blocks.size(), false);
    }
    // The same point again? Compare the parameters bit for bit (a cached point is always finite).
    bool same = memo_.valid;
    for (std::size_t b = 0, k = 0; same && b < blocks.size(); ++b)
        for (int c = 0; same && c < blocks[b]; ++c, ++k)
            same = memo_.parameters[k] == parameters[b][c];
    if (same && jacobians != nullptr)
        for (std::size_t b = 0; same && b < blocks.size(); ++b)
            same = jacobians[b] == nullptr || memo_.hasJacobian[b];
    if (same)
    {
        std::copy(memo_.residuals.begin(), memo_.residuals.end(), residuals);
        if (jacobians != nullptr)
            for (std::size_t b = 0; b < blocks.size(); ++b)
                if (jacobians[b] != nullptr)
                    std::copy(memo_.jacobians[b].begin(), memo_.jacobians[b].end(), jacobians[b]);
        return true;
    }
    memo_.valid = false;
    if (!evaluateParts(parameters, residuals, jacobians))
        return false;
    for (std::size_t b = 0, k = 0; b < blocks.size(); ++b)
        for (int c = 0; c < blocks[b]; ++c, ++k)
            memo_.parameters[k] = parameters[b][c];
    std::copy(residuals, residuals + m, memo_.residuals.begin());
    for (std::size_t b = 0; b < blocks.size(); ++b)
    {
        memo_.hasJacobian[b] = jacobians != nullptr && jacobians[b] != nullptr;
        if (memo_.hasJacobian[b])
            memo_.jacobians[b].assign(jacobians[b], jacobians[b] + m * static_cast<std::size_t>(blocks[b]));
    }
    memo_.valid = true;
    return true;
}

bool StackedFactor::evaluateParts(double const *const *parameters, double *residuals, double **jacobians) const
{
    const auto &blocks = parameter_block_sizes();
    if (jacobians != nullptr)
        for (std::size_t b = 0; b < blocks.size(); ++b)
            if (jacobians[b] != nullptr)
                std::fill_n(jacobians[b], num_residuals() * blocks[b], 0.0);
    std::array<const double *, MAX_INPUTS> partParameters{};
    std::array<double *, MAX_INPUTS> partJacobians{};
    std::array<std::array<double, MAX_JACOBIAN>, MAX_INPUTS> buffers;
    for (const Part &part : parts_)
    {
        const auto &sizes = part.factor->parameter_block_sizes();
        const int rows = part.factor->num_residuals();
        bool wantsJacobian = false;
        for (std::size_t j = 0; j < part.inputs.size(); ++j)
        {
            partParameters[j] = parameters[part.inputs[j].block] + part.inputs[j].offset;
            const bool wanted = jacobians != nullptr && jacobians[part.inputs[j].block] != nullptr;
            partJacobians[j] = wanted ? buffers[j].data() : nullptr;
            wantsJacobian = wantsJacobian || wanted;
        }
        if (!part.factor->Evaluate(partParameters.data(), residuals + part.row,
                                   wantsJacobian ? partJacobians.data() : nullptr))
            return false;
        for (std::size_t j = 0; j < part.inputs.size(); ++j)
        {
            if (partJacobians[j] == nullptr)
                continue;
            const int width = blocks[part.inputs[j].block];
            double *target = jacobians[part.inputs[j].block] + part.row * width + part.inputs[j].offset;
            for (int r = 0; r < rows; ++r)
                for (int c = 0; c < sizes[j]; ++c)
                    target[r * width + c] += buffers[j][r * sizes[j] + c];
        }
    }
    return true;
}
}  // namespace stplan::optimization
