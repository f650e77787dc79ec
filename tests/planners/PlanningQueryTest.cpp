// The one query reader of every stplan planner: what it reads, the status and the OMPL error it gives for each
// missing piece, and how a planner's needs change that.
#include <gtest/gtest.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/util/Console.h>

#include <string>
#include <vector>

#include "common/PlannerFixtures.h"
#include "stplan/ompl_ext/StateTimeSetup.h"
#include "stplan/planners/PlanningQuery.h"

using stplan::planners::PlanningQuery;
namespace ext = stplan::ext;
namespace world = stplan::world;
namespace ob = ompl::base;

namespace
{
/** A planner that only reads its query, for the test to look at. */
class QueryReader : public ob::Planner
{
public:
    explicit QueryReader(const ob::SpaceInformationPtr &si) : ob::Planner(si, "Reader") {}

    ob::PlannerStatus solve(const ob::PlannerTerminationCondition &) override { return ob::PlannerStatus::UNKNOWN; }

    PlanningQuery read(const PlanningQuery::Needs &needs) { return PlanningQuery::read(*this, pis_, needs); }
};

/** Keeps the OMPL errors logged while it lives. */
class ErrorLog : public ompl::msg::OutputHandler
{
public:
    ErrorLog() { ompl::msg::useOutputHandler(this); }
    ~ErrorLog() override { ompl::msg::restorePreviousOutputHandler(); }

    void log(const std::string &text, ompl::msg::LogLevel level, const char *, int) override
    {
        if (level == ompl::msg::LOG_ERROR)
            errors.push_back(text);
    }

    std::vector<std::string> errors;
};

class PlanningQueryTest : public ::testing::Test
{
protected:
    PlanningQueryTest()
    {
        setup_->setQuery({1.0, 5.0}, {0.3, 0.0}, 2.0, {9.0, 5.0});
        reader_->setProblemDefinition(setup_->getProblemDefinition());
    }

    std::shared_ptr<ext::StateTimeSetup> setup_ = stplan::test::makeSquareSetup(world::MovingObstacles());
    std::shared_ptr<QueryReader> reader_ = std::make_shared<QueryReader>(setup_->getSpaceInformation());
};
}  // namespace

TEST_F(PlanningQueryTest, ReadsTheGoalTheCheckerAndTheStart)
{
    ErrorLog log;
    const PlanningQuery query = reader_->read(PlanningQuery::Needs());
    EXPECT_EQ(query.status, ob::PlannerStatus::UNKNOWN);
    EXPECT_EQ(query.goal, setup_->getProblemDefinition()->getGoal().get());
    EXPECT_EQ(query.checker.get(), setup_->getSpaceInformation()->getStateValidityChecker().get());
    EXPECT_EQ(query.start, setup_->getProblemDefinition()->getStartState(0));
    EXPECT_TRUE(log.errors.empty());
}

TEST_F(PlanningQueryTest, AGoalOfAnotherTypeIsUnrecognized)
{
    setup_->getProblemDefinition()->setGoal(std::make_shared<ob::GoalState>(setup_->getSpaceInformation()));
    ErrorLog log;
    const PlanningQuery query = reader_->read(PlanningQuery::Needs());
    EXPECT_EQ(query.status, ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE);
    EXPECT_EQ(query.goal, nullptr);
    EXPECT_EQ(log.errors, (std::vector<std::string>{"Reader: the goal must be a StateTimeGoalRegion"}));
}

TEST_F(PlanningQueryTest, AMissingCheckerGivesThePlannersOwnStatusOrIsNotReadAtAll)
{
    setup_->getSpaceInformation()->setStateValidityChecker(
        std::make_shared<ob::AllValidStateValidityChecker>(setup_->getSpaceInformation()));
    {
        ErrorLog log;
        EXPECT_EQ(reader_->read(PlanningQuery::Needs()).status, ob::PlannerStatus::CRASH);
        EXPECT_EQ(reader_->read({ob::PlannerStatus::ABORT, false}).status, ob::PlannerStatus::ABORT);
        EXPECT_EQ(log.errors,
                  (std::vector<std::string>(2, "Reader: the validity checker must be a StateTimeValidityChecker")));
    }
    ErrorLog log;
    const PlanningQuery query = reader_->read({ob::PlannerStatus::UNKNOWN, false});
    EXPECT_EQ(query.status, ob::PlannerStatus::UNKNOWN);
    EXPECT_EQ(query.checker, nullptr);
    EXPECT_EQ(query.start, setup_->getProblemDefinition()->getStartState(0));
    EXPECT_TRUE(log.errors.empty());
}

TEST_F(PlanningQueryTest, EachReadTakesTheNextStartUnlessItStartsFromTheFirst)
{
    ErrorLog log;
    EXPECT_EQ(reader_->read({ob::PlannerStatus::CRASH, true}).status, ob::PlannerStatus::UNKNOWN);
    EXPECT_EQ(reader_->read({ob::PlannerStatus::CRASH, true}).status, ob::PlannerStatus::UNKNOWN);
    EXPECT_TRUE(log.errors.empty());
    // Without starting from the first, the one start state has been taken already.
    const PlanningQuery query = reader_->read({ob::PlannerStatus::CRASH, false});
    EXPECT_EQ(query.status, ob::PlannerStatus::INVALID_START);
    EXPECT_EQ(query.start, nullptr);
    EXPECT_EQ(log.errors, (std::vector<std::string>{"Reader: no valid start state"}));
}

TEST_F(PlanningQueryTest, AStartInCollisionIsAnInvalidStart)
{
    setup_->setObstacles(world::MovingObstacles({stplan::test::movingDisc(1, {1.0, 5.0}, {0.0, 0.0}, 0.5)}));
    ErrorLog log;
    EXPECT_EQ(reader_->read({ob::PlannerStatus::ABORT, true}).status, ob::PlannerStatus::INVALID_START);
    EXPECT_EQ(log.errors, (std::vector<std::string>{"Reader: no valid start state"}));
}
