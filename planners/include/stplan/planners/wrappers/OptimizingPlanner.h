#pragma once

#include <ompl/base/Planner.h>
#include <ompl/geometric/PathGeometric.h>

#include <cstddef>
#include <map>
#include <memory>
#include <string>

#include "stplan/ompl_ext/SelfValidatingPlanner.h"
#include "stplan/optimization/TrajectoryOptimizer.h"
#include "stplan/world/DynamicEnvironment.h"

namespace stplan::planners
{
OMPL_CLASS_FORWARD(OptimizingPlanner);

/** \brief The `X+TESDF` decorator: any state-time planner X followed by the Timed-ESDF back end
    (stplan::optimization::TrajectoryOptimizer), as one ompl::base::Planner. `ST` is `ST-FE+TESDF`.

    solve(ptc) runs the inner planner under ptc, then optimizes its solution path under the same ptc and replaces
    the problem definition's solution with the result: optimized if it passes the exact motion validator at least
    as far as the input did, the inner planner's own path otherwise (a fallback, counted). An exact solution keeps
    its end point fixed (it satisfies the goal), a partial one is held to its end softly; the returned status is the
    inner planner's. The first support state is the problem's start state, with its velocity (the robot's current
    one), so the back end smooths the change from the robot's motion to the plan.

    Warm start (tesdf_warm_start): in a receding-horizon loop the previous solve's optimized trajectory, from the
    robot's state on, is close to this solve's optimum. When the query starts on that trajectory (its start time
    strictly inside it, its start position on it within 1 um), and the rest of it still passes the exact motion
    validator against the current obstacles and reaches the goal, it is optimized instead of the inner planner's
    path, from its own velocities and without new end slack, unless the inner planner found an exact path that,
    with the slack the back end would give it, arrives earlier (a new, faster way: the homotopy changed). The
    inner planner runs either way. A query that does not continue the last trajectory (a new trial, or an OMPL
    benchmark repeating one query) starts cold.

    Parameters: the inner planner's, forwarded under their own names, plus the back end's under the prefix
    `tesdf_` (tesdf_qc, tesdf_epsilon, tesdf_sigma, tesdf_time_step, tesdf_iterations, tesdf_end_slack,
    tesdf_slack_acceleration, tesdf_swept, tesdf_swept_motion, tesdf_field, tesdf_solver, tesdf_warm_start), so that a
   planner parameter set by name reaches both.

    Requires a stplan::ext::StateTimeValidityChecker (the back end reads the predicted obstacles, the static
    polygons and the boundary from its environment), like the front end does.

    @par External documentation
    H. Zhu, et al., Online State-Time Trajectory Planning Using Timed-ESDF in Highly Dynamic Environments, Section V. */
class OptimizingPlanner : public ompl::base::Planner, public ext::SelfValidatingPlanner
{
public:
    /** \brief Wraps inner (which must use the same SpaceInformation); name is the registered name, e.g. "RRT+TESDF".
        Throws stplan::world::Exception for a null inner planner or invalid options. */
    OptimizingPlanner(const ompl::base::SpaceInformationPtr &si, ompl::base::PlannerPtr inner, const std::string &name,
                      const optimization::TrajectoryOptimizer::Options &options);
    OptimizingPlanner(const ompl::base::SpaceInformationPtr &si, ompl::base::PlannerPtr inner, const std::string &name);
    ~OptimizingPlanner() override = default;

    ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition &ptc) override;
    void setProblemDefinition(const ompl::base::ProblemDefinitionPtr &pdef) override;
    void getPlannerData(ompl::base::PlannerData &data) const override;
    void clear() override;
    void clearQuery() override;
    void setup() override;

    /** \brief The wrapped planner. */
    const ompl::base::PlannerPtr &getInnerPlanner() const { return inner_; }

    /** \brief All back-end settings at once; throws stplan::world::Exception if they are not valid. */
    void setOptimizerOptions(const optimization::TrajectoryOptimizer::Options &options);
    const optimization::TrajectoryOptimizer::Options &getOptimizerOptions() const { return optimizer_.options(); }

    /** \brief Qc = qc I of the GP prior, m^2/s^3, positive (tesdf_qc). */
    void setQc(double qc) { setOption(&Options::qc, qc); }
    double getQc() const { return getOptimizerOptions().qc; }
    /** \brief Safety margin eps beyond the safe distance, m, >= 0 (tesdf_epsilon). */
    void setEpsilon(double epsilon) { setOption(&Options::epsilon, epsilon); }
    double getEpsilon() const { return getOptimizerOptions().epsilon; }
    /** \brief sigma of the obstacle likelihood, m, positive (tesdf_sigma). */
    void setSigma(double sigma) { setOption(&Options::sigmaObstacle, sigma); }
    double getSigma() const { return getOptimizerOptions().sigmaObstacle; }
    /** \brief Spacing d_t of the support states, s, in [0.01, 1] (tesdf_time_step). */
    void setTimeStep(double timeStep) { setOption(&Options::timeStep, timeStep); }
    double getTimeStep() const { return getOptimizerOptions().timeStep; }
    /** \brief Levenberg-Marquardt iterations at most, >= 1 (tesdf_iterations). */
    void setIterations(int iterations) { setOption(&Options::maxIterations, iterations); }
    int getIterations() const { return getOptimizerOptions().maxIterations; }
    /** \brief The most time the back end may add after the inner path's end, s, >= 0 (tesdf_end_slack). */
    void setEndSlack(double slack) { setOption(&Options::endTimeSlack, slack); }
    double getEndSlack() const { return getOptimizerOptions().endTimeSlack; }
    /** \brief Clearance the support states prefer from the workspace border, m, >= 0; 0 turns the term off
        (tesdf_boundary_clearance). */
    void setBoundaryClearance(double clearance) { setOption(&Options::boundaryClearance, clearance); }
    double getBoundaryClearance() const { return getOptimizerOptions().boundaryClearance; }
    /** \brief sigma of the boundary clearance term, m, positive (tesdf_boundary_sigma). */
    void setBoundaryClearanceSigma(double sigma) { setOption(&Options::sigmaBoundaryClearance, sigma); }
    double getBoundaryClearanceSigma() const { return getOptimizerOptions().sigmaBoundaryClearance; }
    /** \brief The acceleration the end slack assumes for changing velocity, m/s^2, positive
        (tesdf_slack_acceleration); smaller values give more slack. */
    void setSlackAcceleration(double acceleration) { setOption(&Options::slackAcceleration, acceleration); }
    double getSlackAcceleration() const { return getOptimizerOptions().slackAcceleration; }
    /** \brief "segment" (the paper's extended velocity obstacle) or "synchronized" (tesdf_swept). */
    void setSweptQuery(const std::string &query);
    std::string getSweptQuery() const;
    /** \brief "velocity" (the paper's swept term along p_i + v_i s) or "chord" (along the straight motion to the
        next support state, the first motion included; tesdf_swept_motion). */
    void setSweptMotion(const std::string &motion);
    std::string getSweptMotion() const;
    /** \brief "analytic" (exact, default) or "grid" (per-slice distance transforms) (tesdf_field). */
    void setField(const std::string &field);
    std::string getField() const;
    /** \brief "chain" (the default: Ceres's Levenberg-Marquardt steps on the block-tridiagonal normal equations) or
        "ceres" (ceres::Solve itself, the reference) (tesdf_solver). */
    void setSolver(const std::string &solver);
    std::string getSolver() const;

    /** \brief Whether a solve that continues the previous solve's trajectory optimizes that trajectory instead of
        the inner planner's path (tesdf_warm_start, on by default; see the class comment). Turning it off forgets
        the trajectory. */
    void setWarmStart(bool warmStart);
    bool getWarmStart() const { return warmStart_; }
    /** \brief Whether the last solve was warm-started, and how many solves were since construction. */
    bool getLastWarmStarted() const { return lastWarmStarted_; }
    std::size_t getWarmStartCount() const { return warmStartCount_; }

    /** \brief Wall-clock time of the last solve's inner planner and back end, ms (0 before the first solve). */
    double getLastFrontEndMs() const { return lastFrontEndMs_; }
    double getLastBackEndMs() const { return lastBackEndMs_; }
    /** \brief The back end's summary of the last solve (SKIPPED when the inner planner found no path). */
    const optimization::TrajectoryOptimizer::Summary &getLastSummary() const { return lastSummary_; }
    /** \brief How many solves ran the back end, and how many of those returned the inner path (fallbacks), since
        construction (clear() does not reset them: they describe a whole closed-loop trial). */
    std::size_t getOptimizedCount() const { return optimizedCount_; }
    std::size_t getFallbackCount() const { return fallbackCount_; }

    /** \brief An ompl::tools::Benchmark post-run event: for an OptimizingPlanner, adds the last solve's front-end
        and back-end times and the back end's figures to the run's properties ("front_end_time_s REAL",
        "back_end_time_s REAL", "back_end_cost REAL", "back_end_initial_cost REAL", "back_end_iterations INTEGER",
        "back_end_fallback BOOLEAN", "back_end_input_valid BOOLEAN", "back_end_mean_sq_accel_m2_s4 REAL",
        "back_end_input_mean_sq_accel_m2_s4 REAL"; each name with its unit, the costs unitless); leaves other planners'
       runs alone. Attach with benchmark.setPostRunEvent(&OptimizingPlanner::addRunProperties). */
    static void addRunProperties(const ompl::base::PlannerPtr &planner, std::map<std::string, std::string> &properties);

private:
    ompl::base::PlannerPtr inner_;
    optimization::TrajectoryOptimizer optimizer_;
    world::DynamicEnvironmentPtr environment_;
    double lastFrontEndMs_{0.0};
    double lastBackEndMs_{0.0};
    optimization::TrajectoryOptimizer::Summary lastSummary_;
    std::size_t optimizedCount_{0};
    std::size_t fallbackCount_{0};
    bool warmStart_{true};
    bool lastWarmStarted_{false};
    std::size_t warmStartCount_{0};
    /** The last solve's returned trajectory if it reached the goal (kept across clear(): see the class comment). */
    std::shared_ptr<ompl::geometric::PathGeometric> previous_;

    using Options = optimization::TrajectoryOptimizer::Options;

    /** Applies setter to a copy of the back end's options; throws stplan::world::Exception, changing nothing, if the
        result is not valid. */
    template <class Setter>
    void updateOptions(Setter &&setter);
    /** Sets one field of the back end's options (double or int), as updateOptions does. */
    template <class T>
    void setOption(T Options::*field, T value);
};
}  // namespace stplan::planners
