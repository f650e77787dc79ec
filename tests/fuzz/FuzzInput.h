#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <stdexcept>
#include <string>

namespace stplan::fuzz
{
/** \brief The readers take a path, so a fuzz input is written to a file of its own (one per process, rewritten for
    every input) with the given suffix, which decides how ScenarioCatalog reads it. */
class FuzzInput
{
public:
    explicit FuzzInput(const std::string &suffix) : path_("/tmp/stplan_fuzz_" + std::to_string(::getpid()) + suffix) {}
    ~FuzzInput() { ::unlink(path_.c_str()); }
    FuzzInput(const FuzzInput &) = delete;
    FuzzInput &operator=(const FuzzInput &) = delete;

    /** \brief Writes the bytes to the file and returns its path. */
    const std::string &write(const std::uint8_t *data, std::size_t size) const
    {
        std::ofstream out(path_, std::ios::binary | std::ios::trunc);
        out.write(reinterpret_cast<const char *>(data), static_cast<std::streamsize>(size));
        if (!out)
            throw std::runtime_error("cannot write " + path_);
        return path_;
    }

private:
    std::string path_;
};
}  // namespace stplan::fuzz
