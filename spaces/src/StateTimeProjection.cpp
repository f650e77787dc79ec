#include "stplan/spaces/StateTimeProjection.h"

#include "stplan/spaces/StateTimeSpace.h"

namespace stplan::spaces
{
StateTimeProjection::StateTimeProjection(const ompl::base::StateSpace *space) : ompl::base::ProjectionEvaluator(space)
{
}

void StateTimeProjection::defaultCellSizes()
{
    const auto *space = space_->as<StateTimeSpace>();
    const auto &bounds = space->getPositionBounds();
    cellSizes_.resize(3);
    cellSizes_[0] = (bounds.high[0] - bounds.low[0]) / 20.0;
    cellSizes_[1] = (bounds.high[1] - bounds.low[1]) / 20.0;
    cellSizes_[2] = (space->getTimeMax() - space->getTimeMin()) / 20.0;
}

void StateTimeProjection::project(const ompl::base::State *state, Eigen::Ref<Eigen::VectorXd> projection) const
{
    const auto *s = state->as<StateTimeSpace::StateType>();
    projection(0) = s->x();
    projection(1) = s->y();
    projection(2) = s->time();
}
}  // namespace stplan::spaces
