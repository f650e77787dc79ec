#pragma once

#include <ompl/geometric/PathGeometric.h>

#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace stplan::optimization
{
/** \brief The support states xi_i = (p_i, v_i) at times t_i of the back end (docs/DESIGN.md Section 5): the variables
    of the MAP problem, resampled from any state-time path and turned back into one.

    Times: t_i = t_0 + i dt for i < F, and t_F = the input's end time, where F is chosen so that the last interval
    lies in [dt/2, 3 dt/2) (so only the last interval may differ from dt, and the support ends exactly where the
    input does). Then slackSteps more states follow at spacing dt, held at the input's end point: room for the
    optimizer to arrive a little later than the front end, which a trajectory that must first accelerate from the
    robot's current velocity needs when the front end drives at full speed.

    Positions interpolate the input linearly (its straight segments, held after its end); each velocity is that of
    the straight motion to the next support state (the last state repeats the one before), so that the GP prior's
    position error is zero on the initial guess and its velocity error is the input's change of velocity. */
class SupportTrajectory
{
public:
    SupportTrajectory() = default;

    /** \brief The most support states: each is a variable block of the optimizer, and each costs a walk along the
        input. */
    static constexpr std::size_t MAX_STATES = 100000;

    /** \brief Resamples a state-time path (stplan::spaces::StateTimeSpace states, times increasing) at the nominal
        spacing timeStep (s, positive), plus slackSteps >= 0 held states. A path of one state gives one state.
        Throws stplan::world::Exception, before resampling, when that would be more than MAX_STATES states (a path over
        10000 s at 0.1 s, or with a non-finite duration); the optimizer then returns its input. */
    static SupportTrajectory fromPath(const ompl::geometric::PathGeometric &path, double timeStep, int slackSteps);

    /** \brief The position a state-time path prescribes at time t (linear between states, held beyond its ends). */
    static Eigen::Vector2d positionAt(const ompl::geometric::PathGeometric &path, double t);

    /** \brief The velocity annotation of a state-time path at time t: its states' velocities, linear between
        states, held beyond its ends (for a path of toPath(), the smooth trajectory's velocity there). */
    static Eigen::Vector2d annotatedVelocityAt(const ompl::geometric::PathGeometric &path, double t);

    std::size_t size() const { return times_.size(); }
    /** \brief Support times, s. */
    const std::vector<double> &times() const { return times_; }
    /** \brief Support positions, m. */
    std::vector<Eigen::Vector2d> &positions() { return positions_; }
    const std::vector<Eigen::Vector2d> &positions() const { return positions_; }
    /** \brief Support velocities, m/s. */
    std::vector<Eigen::Vector2d> &velocities() { return velocities_; }
    const std::vector<Eigen::Vector2d> &velocities() const { return velocities_; }
    /** \brief Index of the state at the input's end time (size() - 1 - slack steps). */
    std::size_t inputEndIndex() const { return inputEndIndex_; }

    /** \brief The path of the support states: one waypoint per state at time t_i and position p_i, annotated with
        its velocity v_i (clamped to the space's per-axis bound): the velocity of the smooth trajectory the GP prior
        models through the states, which the robot tracks, while the path's motions are the straight chords between
        them (what the motion validator checks and the closed loop executes). For the initial guess of fromPath()
        v_i is the velocity of the chord that leaves state i. */
    ompl::geometric::PathGeometric toPath(const ompl::base::SpaceInformationPtr &si) const;

private:
    std::vector<double> times_;
    std::vector<Eigen::Vector2d> positions_;
    std::vector<Eigen::Vector2d> velocities_;
    std::size_t inputEndIndex_{0};
};
}  // namespace stplan::optimization
