#pragma once

#include <ompl/base/ProjectionEvaluator.h>

namespace stplan::spaces
{
/** \brief The default projection of StateTimeSpace: (x, y, t). Velocity is left out because cells of position and
    time are what grid-based planners (KPIECE, SBL, ...) should spread over. Cell sizes are a twentieth of the
    position bounds and of the time window. */
class StateTimeProjection : public ompl::base::ProjectionEvaluator
{
public:
    explicit StateTimeProjection(const ompl::base::StateSpace *space);

    unsigned int getDimension() const override { return 3; }
    void defaultCellSizes() override;
    void project(const ompl::base::State *state, Eigen::Ref<Eigen::VectorXd> projection) const override;
};
}  // namespace stplan::spaces
