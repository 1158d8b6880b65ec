// The table a render task keeps of the frames it rendered (`celkit render --record FILE`), which the
// farm's last job turns into the manifest (`celkit farm manifest`). One tab-separated line per frame:
// frame, output (absolute), node (host name), seconds (the frame's wall time), device, finished (UTC,
// ISO 8601); a header line starts with '#'. The file is rewritten atomically after each frame, so a
// killed task leaves the frames it finished, and a task run again replaces its own file.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace celkit::cli {

struct FrameRecord {
    int frame = 0;
    std::string output, node;
    double seconds = 0.0;
    std::string device, finished;
};

class FrameRecords {
public:
    explicit FrameRecords(std::filesystem::path file);  // empty: records nothing
    void add(int frame, const std::string& output, double seconds, const std::string& device);

private:
    std::filesystem::path file_;
    std::vector<FrameRecord> rows_;
};

// IoError naming file:line for a malformed line.
std::vector<FrameRecord> read_records(const std::filesystem::path& file);

// This machine's host name (the node a record names).
std::string host_name();

}  // namespace celkit::cli
