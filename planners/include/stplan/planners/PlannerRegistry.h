#pragma once

#include <ompl/base/Planner.h>

#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace stplan::planners
{
/** \brief The one place where planner names map to allocators. Every planner stplan can run, its own and OMPL's,
    is created here by name, so the command-line tool, the closed-loop runner and the OMPL benchmark runner all
    accept the same names. A registry is a value, not a global: build it with withDefaults() and add your own
    planner with add() (see the README, "Extending stplan", and docs/EXTENDING.md). */
class PlannerRegistry
{
public:
    using Allocator = std::function<ompl::base::PlannerPtr(const ompl::base::SpaceInformationPtr &)>;

    /** \brief A registry holding every planner built into stplan. */
    static PlannerRegistry withDefaults();

    /** \brief Registers a planner; throws stplan::world::Exception if the name is taken or empty. */
    void add(const std::string &name, Allocator allocator, const std::string &description);

    bool contains(const std::string &name) const;

    /** \brief Allocates the named planner; throws stplan::world::UnknownNameError ("unknown planner 'NAME' (known:
       ...)", kind "planner") for a name that is not registered. */
    ompl::base::PlannerPtr create(const std::string &name, const ompl::base::SpaceInformationPtr &si) const;

    /** \brief All names, in registration order. */
    std::vector<std::string> names() const;

    /** \brief The one-line description given to add(); throws stplan::world::UnknownNameError as create() does. */
    const std::string &description(const std::string &name) const;

    /** \brief Registers `X+TESDF` (X, then the Timed-ESDF back end: OptimizingPlanner) for every planner X that has
        none yet, and `ST` (= `ST-FE+TESDF`, the paper's planner) once `ST-FE` is registered. withDefaults() calls it
        last; call it again after adding planners of your own to give them variants too. Variants get no variants
        of their own. */
    void addOptimizedVariants();

private:
    struct Entry
    {
        Allocator allocator;
        std::string description;
    };
    std::vector<std::string> order_;
    std::map<std::string, Entry> entries_;
    /** Names registered by addOptimizedVariants(). */
    std::set<std::string> variants_;
};
}  // namespace stplan::planners
