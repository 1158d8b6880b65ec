// All-or-nothing outputs (core/output_group.hpp) and stale temporaries (io::write_file_atomic): two
// spellings of one file are refused, nothing is replaced before commit and nothing is left behind
// without it, a missing directory is named, and the temporaries of a killed writer are removed while
// those of a running one are kept.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "celkit/core/error.hpp"
#include "celkit/core/image_io.hpp"
#include "celkit/core/output_group.hpp"

namespace celkit::test {
namespace {

namespace fs = std::filesystem;

class OutputGroup : public ::testing::Test {
protected:
    void SetUp() override
    {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir_ = fs::path(::testing::TempDir()) / ("celkit_outputs_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
        fs::remove_all(dir_);
        fs::create_directories(dir_ / "sub");
    }
    void TearDown() override { fs::remove_all(dir_); }

    void put(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }
    std::string text(const fs::path& p)
    {
        std::ifstream in(p, std::ios::binary);
        return std::string(std::istreambuf_iterator<char>(in), {});
    }
    int files() const
    {
        int n = 0;
        for (const auto& e : fs::directory_iterator(dir_)) n += e.is_regular_file();
        return n;
    }
    static void write(const fs::path& p, const std::string& s)
    {
        io::write_file_atomic(p, std::as_bytes(std::span(s.data(), s.size())));
    }

    fs::path dir_;
};

TEST_F(OutputGroup, TwoNamesOfOneFileAreRefused)
{
    io::OutputGroup g;
    g.stage(dir_ / "x.png", "--labels");
    for (const fs::path& same : {dir_ / "." / "x.png", dir_ / "sub" / ".." / "x.png"}) {
        try {
            g.stage(same, "--preview");
            ADD_FAILURE() << same << " was accepted";
        } catch (const IoError& e) {
            const std::string m = e.what();
            EXPECT_NE(m.find("--preview and --labels"), std::string::npos) << m;
            EXPECT_NE(m.find("name the same file"), std::string::npos) << m;
        }
    }
    EXPECT_NO_THROW(g.stage(dir_ / "sub" / "x.png", "--classes"));  // another directory: another file
}

TEST_F(OutputGroup, NothingIsReplacedWithoutCommitAndNothingLeftBehind)
{
    put(dir_ / "a.txt", "old a");
    {
        io::OutputGroup g;
        write(g.stage(dir_ / "a.txt", "first"), "new a");
        write(g.stage(dir_ / "b.txt", "second"), "new b");
        // A later output fails here: the group goes out of scope without commit.
    }
    EXPECT_EQ(text(dir_ / "a.txt"), "old a");
    EXPECT_FALSE(fs::exists(dir_ / "b.txt"));
    EXPECT_EQ(files(), 1);  // no staging file left
    {
        io::OutputGroup g;
        write(g.stage(dir_ / "a.txt", "first"), "new a");
        write(g.stage(dir_ / "b.txt", "second"), "new b");
        g.commit();
    }
    EXPECT_EQ(text(dir_ / "a.txt"), "new a");
    EXPECT_EQ(text(dir_ / "b.txt"), "new b");
    EXPECT_EQ(files(), 2);
}

TEST_F(OutputGroup, MissingDirectoryIsNamed)
{
    io::OutputGroup g;
    try {
        g.stage(dir_ / "nope" / "x.png", "--preview");
        ADD_FAILURE() << "accepted";
    } catch (const IoError& e) {
        EXPECT_NE(std::string(e.what()).find("--preview: the directory"), std::string::npos) << e.what();
    }
    EXPECT_THROW(g.stage(dir_ / "sub", "-o"), IoError);  // a directory is not a file
}

TEST_F(OutputGroup, TemporariesOfAKilledWriterAreRemoved)
{
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) ::_exit(0);
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);  // `child` runs no more
    const std::string dead = std::to_string(child), alive = std::to_string(::getpid());
    put(dir_ / (".x.txt.tmp-" + dead + "-abcdefgh"), "left by a kill");
    put(dir_ / (".x.txt.tmp-" + alive + "-abcdefgh"), "being written");
    put(dir_ / (".x.txt.pending-" + dead + "-0badf00d.txt"), "left by a kill");
    put(dir_ / (".y.txt.tmp-" + dead + "-abcdefgh"), "another file's");
    write(dir_ / "x.txt", "x");
    EXPECT_FALSE(fs::exists(dir_ / (".x.txt.tmp-" + dead + "-abcdefgh")));
    EXPECT_TRUE(fs::exists(dir_ / (".x.txt.tmp-" + alive + "-abcdefgh")));
    EXPECT_TRUE(fs::exists(dir_ / (".y.txt.tmp-" + dead + "-abcdefgh")));
    io::OutputGroup g;
    g.stage(dir_ / "x.txt", "-o");
    EXPECT_FALSE(fs::exists(dir_ / (".x.txt.pending-" + dead + "-0badf00d.txt")));
}

}  // namespace
}  // namespace celkit::test
