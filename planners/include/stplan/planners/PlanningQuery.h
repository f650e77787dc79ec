#pragma once

#include <ompl/base/Planner.h>

#include <memory>

#include "stplan/ompl_ext/StateTimeGoalRegion.h"
#include "stplan/ompl_ext/StateTimeValidityChecker.h"

namespace stplan::planners
{
/** \brief What a state-time planner reads from its problem before it plans: the state-time goal, the validity
    checker that holds the predicted obstacles, and the first valid start state. Every stplan planner (Straight,
    ST-FE and the policy planners WG, VO and DC) opens its solve() with read(*this, pis_, needs).

    When something is missing, read() logs an OMPL error naming the planner ("<name>: the goal must be a
    StateTimeGoalRegion", "<name>: the validity checker must be a StateTimeValidityChecker", "<name>: no valid start
    state") and sets status to what solve() returns then: UNRECOGNIZED_GOAL_TYPE, Needs::withoutChecker or
    INVALID_START, checked in that order. Otherwise status is UNKNOWN and every pointer the planner needs is set. */
struct PlanningQuery
{
    /** \brief What a planner needs of its problem, and how it answers when the checker is missing. */
    struct Needs
    {
        /** \brief The status when the validity checker is not a stplan::ext::StateTimeValidityChecker. UNKNOWN for
            a planner that does not read the predicted obstacles: the checker is then neither required nor read. */
        ompl::base::PlannerStatus::StatusType withoutChecker{ompl::base::PlannerStatus::CRASH};
        /** \brief Whether every call starts again from the first input start state (a fresh search per solve);
            otherwise each call takes the next start state not taken yet, as OMPL's PlannerInputStates hands them
            out. */
        bool fromFirstStart{false};
    };

    /** \brief The goal region (position, tolerance and time window). */
    const ext::StateTimeGoalRegion *goal{nullptr};
    /** \brief The validity checker, whose environment holds the predicted obstacles; null when not needed. */
    std::shared_ptr<const ext::StateTimeValidityChecker> checker;
    /** \brief The start state (a stplan::spaces::StateTimeSpace state, with the robot's current velocity). */
    const ompl::base::State *start{nullptr};
    /** \brief UNKNOWN when the query is complete, otherwise the status solve() returns. */
    ompl::base::PlannerStatus status{ompl::base::PlannerStatus::UNKNOWN};

    /** \brief The opening of planner's solve(): planner.checkValidity() (which sets the planner up if needed and
        throws when its problem has no start state or no goal), then the query from the planner's problem
        definition, its space information and inputStates, the planner's own PlannerInputStates. */
    static PlanningQuery read(ompl::base::Planner &planner, ompl::base::PlannerInputStates &inputStates,
                              const Needs &needs);

    /** \brief planner's validity checker as a stplan::ext::StateTimeValidityChecker, for the setup() of a planner
        that reads the predicted obstacles; throws stplan::world::Exception("<name>: the validity checker must be a
        stplan::ext::StateTimeValidityChecker") when it is not one. */
    static const ext::StateTimeValidityChecker &requireChecker(const ompl::base::Planner &planner);
};
}  // namespace stplan::planners
