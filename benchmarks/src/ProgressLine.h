#pragma once

#include <chrono>
#include <ostream>
#include <string>

namespace stplan::benchmarks::detail
{
/** \brief Progress on a stream, as ninja and tqdm write it: on a terminal one line rewritten in place ("\r"),
    elsewhere (a log file, a pipe) a plain line at most every INTERVAL seconds and for the last update, so that a
    log holds lines rather than one endless one. Not thread-safe: callers hold their own lock. */
class ProgressLine
{
public:
    /** \brief Seconds between two lines off a terminal. */
    static constexpr double INTERVAL = 10.0;

    /** \brief Progress to out (nothing when null); terminal: whether out is a terminal (stderrIsTerminal()). */
    ProgressLine(std::ostream *out, bool terminal) : out_(out), terminal_(terminal) {}

    /** \brief Shows text; last: this is the final update (always written). */
    void update(const std::string &text, bool last)
    {
        if (!out_)
            return;
        const auto now = std::chrono::steady_clock::now();
        if (terminal_)
            *out_ << '\r' << text << "        " << (last ? "\n" : "") << std::flush;
        else if (last || !written_ || std::chrono::duration<double>(now - lastLine_).count() >= INTERVAL)
        {
            *out_ << text << '\n' << std::flush;
            lastLine_ = now;
            written_ = true;
        }
        ended_ = last;
    }

    /** \brief Ends a terminal's line that no last update ended. */
    void finish()
    {
        if (out_ && terminal_ && !ended_)
            *out_ << '\n';
    }

private:
    std::ostream *out_;
    bool terminal_;
    bool written_{false};
    bool ended_{false};
    std::chrono::steady_clock::time_point lastLine_;
};

/** \brief Whether the process's standard error is a terminal. */
bool stderrIsTerminal();
}  // namespace stplan::benchmarks::detail
