#pragma once

#include <ompl/base/SpaceInformation.h>

#include <Eigen/Core>
#include <cstddef>

#include "stplan/spaces/StateTimeSpace.h"

namespace stplan::planners::detail
{
/** \brief The space information's answers for motions and states given as positions and times, through two scratch
    states it owns: the exact motion validator on the straight motion from (p0, t0) to (p1, t1), t1 > t0, whose
    states carry the motion's chord velocity, and the validity checker on a state at rest. */
class StraightMotionCheck
{
public:
    explicit StraightMotionCheck(ompl::base::SpaceInformationPtr si)
        : si_(std::move(si)), from_(si_->allocState()), to_(si_->allocState())
    {
    }
    ~StraightMotionCheck()
    {
        si_->freeState(from_);
        si_->freeState(to_);
    }
    StraightMotionCheck(const StraightMotionCheck &) = delete;
    StraightMotionCheck &operator=(const StraightMotionCheck &) = delete;

    /** \brief Whether the motion from (p0, t0) to (p1, t1) passes the motion validator. */
    bool motion(const Eigen::Vector2d &p0, double t0, const Eigen::Vector2d &p1, double t1)
    {
        const Eigen::Vector2d velocity = (p1 - p0) / (t1 - t0);
        from_->as<spaces::StateTimeSpace::StateType>()->set(p0, velocity, t0);
        to_->as<spaces::StateTimeSpace::StateType>()->set(p1, velocity, t1);
        ++motions_;
        return si_->checkMotion(from_, to_);
    }

    /** \brief Whether the state at rest at p at time t is valid. */
    bool state(const Eigen::Vector2d &p, double t)
    {
        from_->as<spaces::StateTimeSpace::StateType>()->set(p, Eigen::Vector2d::Zero(), t);
        return si_->isValid(from_);
    }

    /** \brief How many motions have been checked. */
    std::size_t motionCount() const { return motions_; }

private:
    ompl::base::SpaceInformationPtr si_;
    ompl::base::State *from_;
    ompl::base::State *to_;
    std::size_t motions_{0};
};
}  // namespace stplan::planners::detail
