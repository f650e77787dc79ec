#include <gtest/gtest.h>
#include <ompl/base/ScopedState.h>
#include <ompl/util/RandomNumbers.h>

#include <sstream>
#include <vector>

#include "common/OffsetSpace.h"
#include "stplan/spaces/StateTimeSpace.h"
#include "stplan/world/Exception.h"

namespace ob = ompl::base;
using stplan::spaces::StateTimeSpace;
using stplan::test::offsetSpace;

TEST(StateTimeSpace, PassesOmplSanityChecks)
{
    ompl::RNG::setSeed(1);
    auto space = offsetSpace();
    EXPECT_NO_THROW(space->sanityChecks());
}

TEST(StateTimeSpace, TypedAccessorsRoundTrip)
{
    auto space = offsetSpace();
    ob::ScopedState<StateTimeSpace> s(space);
    s->set({1.0, 3.0}, {0.5, -0.25}, 4.5);
    EXPECT_DOUBLE_EQ(s->x(), 1.0);
    EXPECT_DOUBLE_EQ(s->y(), 3.0);
    EXPECT_DOUBLE_EQ(s->vx(), 0.5);
    EXPECT_DOUBLE_EQ(s->vy(), -0.25);
    EXPECT_DOUBLE_EQ(s->time(), 4.5);
    EXPECT_DOUBLE_EQ(s[0], 1.0);  // the generic OMPL view agrees: x, y, vx, vy, t
    EXPECT_DOUBLE_EQ(s[4], 4.5);
    EXPECT_EQ(space->getDimension(), 5u);
}

TEST(StateTimeSpace, BoundsComeFromWorkspaceSpeedAndWindow)
{
    auto space = offsetSpace();
    EXPECT_DOUBLE_EQ(space->getPositionBounds().low[0], -1.0);
    EXPECT_DOUBLE_EQ(space->getPositionBounds().high[1], 12.0);
    EXPECT_DOUBLE_EQ(space->getVelocitySpace()->getBounds().low[1], -1.5);
    EXPECT_DOUBLE_EQ(space->getVelocitySpace()->getBounds().high[0], 1.5);
    EXPECT_DOUBLE_EQ(space->getTimeMin(), 3.0);
    EXPECT_DOUBLE_EQ(space->getTimeMax(), 8.0);
    space->setTimeBounds(10.0, 15.0);
    EXPECT_DOUBLE_EQ(space->getTimeMin(), 10.0);
    EXPECT_DOUBLE_EQ(space->getTimeMax(), 15.0);
}

TEST(StateTimeSpace, DistanceIsWeightedSumAndSymmetric)
{
    auto space = offsetSpace();
    ob::ScopedState<StateTimeSpace> a(space), b(space);
    a->set({0.0, 3.0}, {0.0, 0.0}, 4.0);
    b->set({3.0, 7.0}, {1.0, 0.0}, 6.0);
    // |dp| = 5, |dv| = 1 with weight 0.1, |dt| = 2 with weight vMax = 1.5.
    EXPECT_NEAR(space->distance(a.get(), b.get()), 5.0 + 0.1 + 3.0, 1e-12);
    EXPECT_DOUBLE_EQ(space->distance(a.get(), b.get()), space->distance(b.get(), a.get()));
    EXPECT_DOUBLE_EQ(space->distance(a.get(), a.get()), 0.0);
}

TEST(StateTimeSpace, InterpolationHitsEndPointsAndMidpoint)
{
    auto space = offsetSpace();
    ob::ScopedState<StateTimeSpace> a(space), b(space), m(space);
    a->set({0.0, 3.0}, {1.0, 0.0}, 4.0);
    b->set({4.0, 5.0}, {-1.0, 1.0}, 6.0);
    space->interpolate(a.get(), b.get(), 0.0, m.get());
    EXPECT_TRUE(space->equalStates(m.get(), a.get()));
    space->interpolate(a.get(), b.get(), 1.0, m.get());
    EXPECT_TRUE(space->equalStates(m.get(), b.get()));
    space->interpolate(a.get(), b.get(), 0.5, m.get());
    EXPECT_DOUBLE_EQ(m->x(), 2.0);
    EXPECT_DOUBLE_EQ(m->y(), 4.0);
    EXPECT_DOUBLE_EQ(m->vx(), 0.0);
    EXPECT_DOUBLE_EQ(m->vy(), 0.5);
    EXPECT_DOUBLE_EQ(m->time(), 5.0);
}

TEST(StateTimeSpace, EnforceBoundsClampsEveryComponent)
{
    auto space = offsetSpace();
    ob::ScopedState<StateTimeSpace> s(space);
    s->set({-5.0, 20.0}, {3.0, -3.0}, 100.0);
    EXPECT_FALSE(space->satisfiesBounds(s.get()));
    space->enforceBounds(s.get());
    EXPECT_TRUE(space->satisfiesBounds(s.get()));
    EXPECT_DOUBLE_EQ(s->x(), -1.0);
    EXPECT_DOUBLE_EQ(s->y(), 12.0);
    EXPECT_DOUBLE_EQ(s->vx(), 1.5);
    EXPECT_DOUBLE_EQ(s->vy(), -1.5);
    EXPECT_DOUBLE_EQ(s->time(), 8.0);
}

TEST(StateTimeSpace, CopyAndEqual)
{
    auto space = offsetSpace();
    ob::ScopedState<StateTimeSpace> a(space), b(space);
    a->set({1.0, 4.0}, {0.2, 0.3}, 5.0);
    space->copyState(b.get(), a.get());
    EXPECT_TRUE(space->equalStates(a.get(), b.get()));
    b->setTime(5.5);
    EXPECT_FALSE(space->equalStates(a.get(), b.get()));
}

TEST(StateTimeSpace, SerializationRoundTrips)
{
    auto space = offsetSpace();
    ob::ScopedState<StateTimeSpace> a(space), b(space);
    a->set({1.25, 4.5}, {-0.75, 0.125}, 6.375);
    std::vector<char> buffer(space->getSerializationLength());
    space->serialize(buffer.data(), a.get());
    space->deserialize(b.get(), buffer.data());
    EXPECT_TRUE(space->equalStates(a.get(), b.get()));
}

TEST(StateTimeSpace, SamplerCoversTheBounds)
{
    ompl::RNG::setSeed(1);
    auto space = offsetSpace();
    auto sampler = space->allocStateSampler();
    ob::ScopedState<StateTimeSpace> s(space);
    double low[5] = {1e9, 1e9, 1e9, 1e9, 1e9};
    double high[5] = {-1e9, -1e9, -1e9, -1e9, -1e9};
    for (int i = 0; i < 20000; ++i)
    {
        sampler->sampleUniform(s.get());
        ASSERT_TRUE(space->satisfiesBounds(s.get()));
        for (int d = 0; d < 5; ++d)
        {
            low[d] = std::min(low[d], s[d]);
            high[d] = std::max(high[d], s[d]);
        }
    }
    const double lo[5] = {-1.0, 2.0, -1.5, -1.5, 3.0};
    const double hi[5] = {9.0, 12.0, 1.5, 1.5, 8.0};
    for (int d = 0; d < 5; ++d)
    {
        // 20000 uniform samples come within 0.1 % of the range of each end.
        EXPECT_LT(low[d] - lo[d], 1e-3 * (hi[d] - lo[d])) << "dimension " << d;
        EXPECT_LT(hi[d] - high[d], 1e-3 * (hi[d] - lo[d])) << "dimension " << d;
    }
}

TEST(StateTimeSpace, DefaultProjectionIsPositionAndTime)
{
    auto space = offsetSpace();
    auto projection = space->getDefaultProjection();
    ASSERT_TRUE(projection);
    EXPECT_EQ(projection->getDimension(), 3u);
    ob::ScopedState<StateTimeSpace> s(space);
    s->set({2.0, 5.0}, {1.0, 1.0}, 7.0);
    Eigen::VectorXd p(3);
    projection->project(s.get(), p);
    EXPECT_DOUBLE_EQ(p(0), 2.0);
    EXPECT_DOUBLE_EQ(p(1), 5.0);
    EXPECT_DOUBLE_EQ(p(2), 7.0);
}

TEST(StateTimeSpace, RejectsBadOptions)
{
    StateTimeSpace::Options options;
    options.vMax = 0.0;
    EXPECT_THROW(StateTimeSpace{options}, stplan::world::Exception);
    options = StateTimeSpace::Options();
    options.positionMax = {0.0, 10.0};
    EXPECT_THROW(StateTimeSpace{options}, stplan::world::Exception);
    options = StateTimeSpace::Options();
    options.timeMax = options.timeMin;
    EXPECT_THROW(StateTimeSpace{options}, stplan::world::Exception);
    options = StateTimeSpace::Options();
    options.vMax = std::numeric_limits<double>::quiet_NaN();
    EXPECT_THROW(StateTimeSpace{options}, stplan::world::Exception);
}
