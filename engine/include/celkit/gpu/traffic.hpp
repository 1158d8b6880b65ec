// GPU work counters for the traffic model (README, "Traffic model"): every dispatch adds the bytes its
// bindings read and write (the bound range of each buffer, width x height x texel size of each image,
// or the bytes a dispatch declares for a binding it only partly touches), every submit and every
// upload or download is counted. The benches take a snapshot before and after a solve or a frame and
// model its time on a device as bytes / bandwidth + dispatches x per-dispatch overhead.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>

namespace celkit::gpu {

struct TrafficSnapshot {
    std::uint64_t dispatches = 0, submits = 0;
    std::uint64_t bytes_read = 0, bytes_written = 0;  // by dispatches
    std::uint64_t uploaded = 0, downloaded = 0;       // host <-> device copies

    std::uint64_t bytes() const { return bytes_read + bytes_written; }
    TrafficSnapshot operator-(const TrafficSnapshot& o) const
    {
        return {dispatches - o.dispatches,       submits - o.submits,   bytes_read - o.bytes_read,
                bytes_written - o.bytes_written, uploaded - o.uploaded, downloaded - o.downloaded};
    }
};

// Per context; the recorders add to it (atomics: the viewer records on two threads).
class TrafficCounters {
public:
    void add_dispatch(std::uint64_t read, std::uint64_t written)
    {
        dispatches_.fetch_add(1, std::memory_order_relaxed);
        read_.fetch_add(read, std::memory_order_relaxed);
        written_.fetch_add(written, std::memory_order_relaxed);
    }
    void add_submit() { submits_.fetch_add(1, std::memory_order_relaxed); }
    void add_upload(std::uint64_t bytes) { uploaded_.fetch_add(bytes, std::memory_order_relaxed); }
    void add_download(std::uint64_t bytes) { downloaded_.fetch_add(bytes, std::memory_order_relaxed); }
    // Work recorded but skipped on the device (indirect dispatches that the device set to zero groups).
    void remove(const TrafficSnapshot& t)
    {
        dispatches_.fetch_sub(t.dispatches, std::memory_order_relaxed);
        read_.fetch_sub(t.bytes_read, std::memory_order_relaxed);
        written_.fetch_sub(t.bytes_written, std::memory_order_relaxed);
    }
    TrafficSnapshot snapshot() const
    {
        return {dispatches_.load(), submits_.load(),  read_.load(),
                written_.load(),    uploaded_.load(), downloaded_.load()};
    }

private:
    std::atomic<std::uint64_t> dispatches_{0}, submits_{0}, read_{0}, written_{0}, uploaded_{0}, downloaded_{0};
};

// The model of a device: time = bytes / bandwidth + dispatches x overhead. It leaves out arithmetic,
// caches (a kernel that reads a neighbour row again is charged once), latency-bound small kernels and
// host work, so it is a floor for bandwidth-bound work, not a prediction of every kernel.
struct DeviceModel {
    std::string name;
    double bandwidth_gbs = 0.0;  // GB/s (1e9 bytes per second)
    double dispatch_us = 0.0;    // per dispatch, barrier included
    double ms(const TrafficSnapshot& t) const
    {
        const double bytes = static_cast<double>(t.bytes());
        return (bandwidth_gbs > 0.0 ? bytes / (bandwidth_gbs * 1e6) : 0.0) +
               static_cast<double>(t.dispatches) * dispatch_us * 1e-3;
    }
};

// The reference GPU of the README's targets: an H100-class card, 3.35 TB/s and 5 us per dispatch
// (assumptions, not measurements).
inline DeviceModel h100_model()
{
    return {"H100-class (assumed 3.35 TB/s, 5 us/dispatch)", 3350.0, 5.0};
}

}  // namespace celkit::gpu
