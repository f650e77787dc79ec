#pragma once

#include <ompl/base/StateSpace.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/TimeStateSpace.h>

#include <Eigen/Core>

namespace stplan::spaces
{
OMPL_CLASS_FORWARD(StateTimeSpace);

/** \brief The state-time space of a holonomic point robot: position p = (x, y) in m, velocity v = (vx, vy) in m/s
    and time t in s, as an OMPL compound of RealVector(2), RealVector(2) and TimeStateSpace.

    Position bounds are the workspace's bounding box; velocity bounds are [-vMax, vMax] per axis (the paper limits
    |vx| and |vy| separately); time bounds are the sampling window [t0, t0 + horizon], which a closed-loop user moves
    forward every planning cycle with setTimeBounds().

    The distance is OMPL's weighted sum of the component distances, so it is a metric and symmetric, as OMPL's checks
    and nearest-neighbour structures want. That time only moves forward, and that the speed is limited, are rules of
    motion, not of distance: they live in the motion validator (stplan::ext::StateTimeMotionValidator).

    A state's velocity is the velocity of the motion that leaves it (piecewise-constant velocity paths); a motion's
    own velocity is always (p2 - p1) / (t2 - t1). */
class StateTimeSpace : public ompl::base::CompoundStateSpace
{
public:
    /** \brief A state-time state with typed accessors. */
    class StateType : public ompl::base::CompoundStateSpace::StateType
    {
    public:
        double x() const { return as<ompl::base::RealVectorStateSpace::StateType>(0)->values[0]; }
        double y() const { return as<ompl::base::RealVectorStateSpace::StateType>(0)->values[1]; }
        double vx() const { return as<ompl::base::RealVectorStateSpace::StateType>(1)->values[0]; }
        double vy() const { return as<ompl::base::RealVectorStateSpace::StateType>(1)->values[1]; }
        /** \brief Time in s. */
        double time() const { return as<ompl::base::TimeStateSpace::StateType>(2)->position; }
        /** \brief Position in m. */
        Eigen::Vector2d position() const { return {x(), y()}; }
        /** \brief Velocity in m/s. */
        Eigen::Vector2d velocity() const { return {vx(), vy()}; }
        void setPosition(double x, double y)
        {
            auto *p = as<ompl::base::RealVectorStateSpace::StateType>(0);
            p->values[0] = x;
            p->values[1] = y;
        }
        void setPosition(const Eigen::Vector2d &p) { setPosition(p.x(), p.y()); }
        void setVelocity(double vx, double vy)
        {
            auto *v = as<ompl::base::RealVectorStateSpace::StateType>(1);
            v->values[0] = vx;
            v->values[1] = vy;
        }
        void setVelocity(const Eigen::Vector2d &v) { setVelocity(v.x(), v.y()); }
        void setTime(double t) { as<ompl::base::TimeStateSpace::StateType>(2)->position = t; }
        /** \brief Sets all five coordinates at once. */
        void set(const Eigen::Vector2d &p, const Eigen::Vector2d &v, double t)
        {
            setPosition(p);
            setVelocity(v);
            setTime(t);
        }
    };

    /** \brief Construction options. */
    struct Options
    {
        /** Lower corner of the workspace's bounding box, m. */
        Eigen::Vector2d positionMin{0.0, 0.0};
        /** Upper corner of the workspace's bounding box, m. Must exceed positionMin on both axes. */
        Eigen::Vector2d positionMax{10.0, 10.0};
        /** Speed limit per axis, m/s: |vx| <= vMax and |vy| <= vMax. Must be positive. */
        double vMax{1.8};
        /** Start of the time sampling window, s. */
        double timeMin{0.0};
        /** End of the time sampling window, s. Must exceed timeMin. */
        double timeMax{5.0};
        /** Weight of velocity in the distance: small, since velocity is an annotation of the path, not a place. */
        double velocityWeight{0.1};
        /** Weight of time in the distance; 0 means vMax, so that one second weighs as much as vMax metres. */
        double timeWeight{0.0};
    };

    /** \brief Builds the space; throws stplan::world::Exception if the options are out of range. */
    explicit StateTimeSpace(const Options &options);
    /** \brief The paper's simulation: [0, 10]^2 m, vMax 1.8 m/s, time window [0, 5] s. */
    StateTimeSpace();
    ~StateTimeSpace() override = default;

    /** \brief The speed limit per axis, m/s. */
    double getVMax() const { return vMax_; }
    /** \brief Changes the speed limit per axis (and the velocity bounds); must be positive. */
    void setVMax(double vMax);

    /** \brief Moves the time sampling window to [timeMin, timeMax]; timeMax must exceed timeMin. */
    void setTimeBounds(double timeMin, double timeMax);
    double getTimeMin() const;
    double getTimeMax() const;

    /** \brief Sets the position bounds (the workspace's bounding box). */
    void setPositionBounds(const Eigen::Vector2d &lower, const Eigen::Vector2d &upper);
    const ompl::base::RealVectorBounds &getPositionBounds() const;

    ompl::base::RealVectorStateSpace *getPositionSpace() const { return as<ompl::base::RealVectorStateSpace>(0); }
    ompl::base::RealVectorStateSpace *getVelocitySpace() const { return as<ompl::base::RealVectorStateSpace>(1); }
    ompl::base::TimeStateSpace *getTimeSpace() const { return as<ompl::base::TimeStateSpace>(2); }

    ompl::base::State *allocState() const override;
    void freeState(ompl::base::State *state) const override;
    void registerProjections() override;

private:
    double vMax_;
};
}  // namespace stplan::spaces
