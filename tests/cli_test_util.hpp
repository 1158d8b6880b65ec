// Helpers of the command-line tests: a fresh scratch directory per test process, and a file's text.
#pragma once

#include <gtest/gtest.h>

#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace celkit::test {

// TempDir()/NAME_PID, emptied.
inline std::filesystem::path fresh_dir(const char* name)
{
    const std::filesystem::path dir =
        std::filesystem::path(::testing::TempDir()) / (std::string(name) + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

inline std::string read_text(const std::filesystem::path& p)
{
    std::ifstream in(p);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace celkit::test
