#include "YamlNesting.h"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <sstream>

#include "stplan/world/Exception.h"

namespace stplan::scenarios::detail
{
namespace
{
/** Counts the open sequences and maps and throws at the first one that goes past the limit. */
class NestingCounter : public YAML::EventHandler
{
public:
    explicit NestingCounter(const std::string &path) : path_(path) {}

    void OnDocumentStart(const YAML::Mark &) override {}
    void OnDocumentEnd() override {}
    void OnNull(const YAML::Mark &, YAML::anchor_t) override {}
    void OnAlias(const YAML::Mark &, YAML::anchor_t) override {}
    void OnScalar(const YAML::Mark &, const std::string &, YAML::anchor_t, const std::string &) override {}
    void OnSequenceStart(const YAML::Mark &mark, const std::string &, YAML::anchor_t,
                         YAML::EmitterStyle::value) override
    {
        open(mark);
    }
    void OnSequenceEnd() override { --depth_; }
    void OnMapStart(const YAML::Mark &mark, const std::string &, YAML::anchor_t, YAML::EmitterStyle::value) override
    {
        open(mark);
    }
    void OnMapEnd() override { --depth_; }

private:
    void open(const YAML::Mark &mark)
    {
        if (++depth_ > MAX_YAML_NESTING)
            throw world::InputError(path_ + ":" + std::to_string(mark.line + 1) + ": nested deeper than " +
                             std::to_string(MAX_YAML_NESTING) + " levels");
    }

    const std::string &path_;
    int depth_{0};
};
}  // namespace

void checkYamlNesting(const std::string &text, const std::string &path)
{
    std::istringstream in(text);
    YAML::Parser parser(in);
    NestingCounter counter(path);
    parser.HandleNextDocument(counter);
}
}  // namespace stplan::scenarios::detail
