// Records of rendered frames (frame_records.hpp).
#include "frame_records.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <span>
#include <sstream>

#include "celkit/core/error.hpp"
#include "celkit/core/image_io.hpp"

namespace celkit::cli {

namespace {

constexpr const char* kHeader = "# frame\toutput\tnode\tseconds\tdevice\tfinished";

// A field may hold no tab or line break.
std::string field(std::string text)
{
    std::replace_if(text.begin(), text.end(), [](char c) { return c == '\t' || c == '\n' || c == '\r'; }, ' ');
    return text;
}

std::string utc_now()
{
    const std::time_t t = std::time(nullptr);
    std::tm tm{};
    gmtime_r(&t, &tm);
    char buf[32];
    std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
    return buf;
}

}  // namespace

std::string host_name()
{
    char buf[256] = {};
    if (gethostname(buf, sizeof buf - 1) != 0) return "unknown";
    return buf;
}

FrameRecords::FrameRecords(std::filesystem::path file) : file_(std::move(file)) {}

void FrameRecords::add(int frame, const std::string& output, double seconds, const std::string& device)
{
    if (file_.empty()) return;
    rows_.push_back({frame, field(output), field(host_name()), seconds, field(device), utc_now()});
    std::string text = std::string(kHeader) + "\n";
    for (const FrameRecord& r : rows_) {
        char secs[32];
        std::snprintf(secs, sizeof secs, "%.3f", r.seconds);
        text += std::to_string(r.frame) + "\t" + r.output + "\t" + r.node + "\t" + secs + "\t" + r.device + "\t" + r.finished + "\n";
    }
    if (file_.has_parent_path()) std::filesystem::create_directories(file_.parent_path());
    io::write_file_atomic(file_, std::as_bytes(std::span(text.data(), text.size())));
}

std::vector<FrameRecord> read_records(const std::filesystem::path& file)
{
    std::ifstream in(file);
    if (!in) throw IoError(file.string() + ": cannot be read");
    std::vector<FrameRecord> rows;
    std::string line;
    for (int n = 1; std::getline(in, line); ++n) {
        if (line.empty() || line[0] == '#') continue;
        std::vector<std::string> f;
        std::stringstream ss(line);
        for (std::string part; std::getline(ss, part, '\t');) f.push_back(part);
        FrameRecord r;
        try {
            if (f.size() != 6) throw InvalidArgument("6 tab-separated fields expected");
            std::size_t used = 0;
            r.frame = std::stoi(f[0], &used);
            if (used != f[0].size() || r.frame < 1) throw InvalidArgument("bad frame number");
            r.seconds = std::stod(f[3], &used);
            if (used != f[3].size()) throw InvalidArgument("bad seconds");
        } catch (const std::exception& e) {
            throw IoError(file.string() + ":" + std::to_string(n) + ": not a frame record (" + e.what() + ")");
        }
        r.output = f[1], r.node = f[2], r.device = f[4], r.finished = f[5];
        rows.push_back(std::move(r));
    }
    return rows;
}

}  // namespace celkit::cli
