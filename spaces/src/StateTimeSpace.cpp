#include "stplan/spaces/StateTimeSpace.h"

#include <cmath>
#include <memory>
#include <string>

#include "stplan/spaces/StateTimeProjection.h"
#include "stplan/world/Exception.h"

namespace stplan::spaces
{
namespace
{
void requireFinite(double value, const char *name)
{
    if (!std::isfinite(value))
        throw world::Exception(std::string("StateTimeSpace: ") + name + " must be finite");
}
}  // namespace

StateTimeSpace::StateTimeSpace() : StateTimeSpace(Options()) {}

StateTimeSpace::StateTimeSpace(const Options &options) : vMax_(options.vMax)
{
    setName("StateTimeSpace");  // what Planner Arena and OMPL's logs show (not the CompoundSpace<N> default)
    type_ = ompl::base::STATE_SPACE_TYPE_COUNT + 17;  // a type id of our own, outside OMPL's enumeration

    requireFinite(options.velocityWeight, "velocityWeight");
    requireFinite(options.timeWeight, "timeWeight");
    if (options.velocityWeight < 0.0 || options.timeWeight < 0.0)
        throw world::Exception("StateTimeSpace: distance weights must not be negative");

    auto position = std::make_shared<ompl::base::RealVectorStateSpace>(2);
    position->setName("position");
    position->setDimensionName(0, "x");
    position->setDimensionName(1, "y");
    auto velocity = std::make_shared<ompl::base::RealVectorStateSpace>(2);
    velocity->setName("velocity");
    velocity->setDimensionName(0, "vx");
    velocity->setDimensionName(1, "vy");
    auto time = std::make_shared<ompl::base::TimeStateSpace>();
    time->setName("time");

    addSubspace(position, 1.0);
    addSubspace(velocity, options.velocityWeight);
    addSubspace(time, options.timeWeight > 0.0 ? options.timeWeight : options.vMax);
    lock();

    setPositionBounds(options.positionMin, options.positionMax);
    setVMax(options.vMax);
    setTimeBounds(options.timeMin, options.timeMax);
}

void StateTimeSpace::setVMax(double vMax)
{
    requireFinite(vMax, "vMax");
    if (vMax <= 0.0)
        throw world::Exception("StateTimeSpace: vMax must be positive, got " + std::to_string(vMax));
    vMax_ = vMax;
    ompl::base::RealVectorBounds bounds(2);
    bounds.setLow(-vMax);
    bounds.setHigh(vMax);
    getVelocitySpace()->setBounds(bounds);
}

void StateTimeSpace::setTimeBounds(double timeMin, double timeMax)
{
    requireFinite(timeMin, "timeMin");
    requireFinite(timeMax, "timeMax");
    if (!(timeMax > timeMin))
        throw world::Exception("StateTimeSpace: the time window must have timeMax > timeMin");
    getTimeSpace()->setBounds(timeMin, timeMax);
}

double StateTimeSpace::getTimeMin() const
{
    return getTimeSpace()->getMinTimeBound();
}

double StateTimeSpace::getTimeMax() const
{
    return getTimeSpace()->getMaxTimeBound();
}

void StateTimeSpace::setPositionBounds(const Eigen::Vector2d &lower, const Eigen::Vector2d &upper)
{
    for (int i = 0; i < 2; ++i)
    {
        requireFinite(lower[i], "position bound");
        requireFinite(upper[i], "position bound");
        if (!(upper[i] > lower[i]))
            throw world::Exception("StateTimeSpace: position bounds must have upper > lower on every axis");
    }
    ompl::base::RealVectorBounds bounds(2);
    bounds.setLow(0, lower.x());
    bounds.setLow(1, lower.y());
    bounds.setHigh(0, upper.x());
    bounds.setHigh(1, upper.y());
    getPositionSpace()->setBounds(bounds);
}

const ompl::base::RealVectorBounds &StateTimeSpace::getPositionBounds() const
{
    return getPositionSpace()->getBounds();
}

ompl::base::State *StateTimeSpace::allocState() const
{
    auto *state = new StateType();
    allocStateComponents(state);
    return state;
}

void StateTimeSpace::freeState(ompl::base::State *state) const
{
    CompoundStateSpace::freeState(state);
}

void StateTimeSpace::registerProjections()
{
    registerDefaultProjection(std::make_shared<StateTimeProjection>(this));
}
}  // namespace stplan::spaces
