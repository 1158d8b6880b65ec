// As-rigid-as-possible registration on the GPU (track/registration.hpp): the algorithm and parameters
// of register_frames_cpu, with every per-iteration step a compute pass over buffers that stay resident
// for the whole registration (shaders/registration_*.comp): block matching (one workgroup per cell),
// the empty-cell fill (rings precomputed here: they do not change between iterations), the Procrustes
// fits, the corner averaging with pins, and the sum of the corner movements. One submit per iteration:
// the radius schedule needs the mean movement, read back as 4 bytes. The dense deformation is a last
// pass, read back with the corner positions.
//
// On the host: input checks, the lattice (build_lattice), the per-cell line pixel lists, pins and the
// fill rings (once, as the CPU reference builds them), the clamp of the target's distance field (the
// GPU exact EDT, read back, clamped and uploaded once) and final_energy (one bilinear read per line
// pixel).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "celkit/gpu/context.hpp"
#include "celkit/gpu/memory.hpp"
#include "celkit/gpu/recorder.hpp"
#include "celkit/ops/distance.hpp"
#include "celkit/track/registration.hpp"
#include "distance_field.hpp"
#include "registration_kernels.hpp"

namespace celkit::track {

namespace {

using detail::DistanceField;

namespace k = registration_gpu;
using gpu::Access;
using gpu::Binding;
using gpu::Buffer;

// The inputs of register_frames_cpu, plus the GPU path's own limit.
void check(const ImageF& source, const ImageU8& mask, const ImageF& target, const RegistrationParams& p)
{
    check_registration_inputs(source, mask, target, p);
    if (static_cast<int>(std::floor(p.initial_radius)) > kRegistrationGpuMaxRadius)
        throw InvalidArgument("registration: the GPU path takes initial_radius < " +
                              std::to_string(kRegistrationGpuMaxRadius + 1));
}

DistanceField target_field(const ImageF& target, const RegistrationParams& params, float max_distance, gpu::Context& context,
                   std::vector<gpu::PassTime>* pass_times)
{
    ops::DistanceParams dp;
    dp.method = ops::DistanceMethod::exact;
    dp.nearest = false;
    dp.allow_empty = true;  // a target without lines: every displacement costs the same
    const ops::DistanceResult r =
        ops::distance_transform_gpu(ops::features_below(target, params.line_threshold), dp, context, pass_times);
    DistanceField f;
    f.w = target.width();
    f.h = target.height();
    f.outside = std::min(params.outside_distance, max_distance);
    const auto src = r.distance.plane(0);
    f.d.resize(src.size());
    for (std::size_t i = 0; i < src.size(); ++i) f.d[i] = std::min(src[i], max_distance);
    return f;
}

// Everything the kernels read that does not change between iterations, built as the CPU reference
// builds its cells, line pixels and pins.
struct Setup {
    std::vector<k::RegistrationCell> cells;
    std::vector<float> uv;                   // (u, v) per line pixel
    std::vector<std::int32_t> cell_of_grid;  // per grid cell: index into cells, or -1
    std::vector<std::int32_t> ring_offset;   // ring k (1..max_ring): ring_cells[ring_offset[k-1], ring_offset[k])
    std::vector<std::int32_t> ring_cells;
    int max_ring = 0;
    std::vector<std::int32_t> corner_cells;       // 4 per corner: 4 * cell + slot in ascending cell order, or -1
    std::vector<std::int32_t> corner_pin_offset;  // corners + 1
    std::vector<std::int32_t> corner_pins;        // (pin, slot) pairs, in pin order per corner
    std::vector<k::RegistrationPin> pins;
    std::vector<float> rest;  // (x, y) per corner
    int max_count = 0;
};

Setup make_setup(const Lattice& lat, const ImageF& source, const ImageU8& support,
                 const std::vector<RegistrationPin>& pins, const RegistrationParams& params)
{
    Setup s;
    const int cs = lat.cell;
    const float cell_f = static_cast<float>(cs);
    s.cell_of_grid.assign(lat.kept.size(), -1);
    for (int j = 0; j < lat.cells_y; ++j)
        for (int i = 0; i < lat.cells_x; ++i) {
            if (!lat.has_cell(i, j)) continue;
            s.cell_of_grid[static_cast<std::size_t>(j * lat.cells_x + i)] = static_cast<std::int32_t>(s.cells.size());
            k::RegistrationCell c{};
            c.corners[0] = lat.corner(i, j);
            c.corners[1] = lat.corner(i + 1, j);
            c.corners[2] = lat.corner(i, j + 1);
            c.corners[3] = lat.corner(i + 1, j + 1);
            c.i = i;
            c.j = j;
            s.cells.push_back(c);
        }
    for (k::RegistrationCell& c : s.cells) {
        c.first = static_cast<std::int32_t>(s.uv.size() / 2);
        const int cx = lat.x0 + c.i * cs, cy = lat.y0 + c.j * cs;
        for (int y = cy; y < std::min(cy + cs, source.height()); ++y)
            for (int x = cx; x < std::min(cx + cs, source.width()); ++x)
                if (support.at(x, y) && source.at(x, y) < params.line_threshold)
                    s.uv.insert(s.uv.end(), {(static_cast<float>(x - cx) + 0.5f) / cell_f,
                                             (static_cast<float>(y - cy) + 0.5f) / cell_f});
        c.count = static_cast<std::int32_t>(s.uv.size() / 2) - c.first;
        c.weight = std::clamp(static_cast<float>(c.count) / cell_f, params.empty_weight, 1.0f);
        c.ring = c.count > 0 ? 0 : -1;
        s.max_count = std::max(s.max_count, c.count);
    }

    // Fill rings: the passes of the CPU's breadth-first fill (a pass reads the cells matched before it).
    s.ring_offset.push_back(0);
    for (int ring = 1;; ++ring) {
        std::vector<std::int32_t> newly;
        for (std::size_t ci = 0; ci < s.cells.size(); ++ci) {
            if (s.cells[ci].ring >= 0) continue;
            bool reached = false;
            for (int dj = -1; dj <= 1 && !reached; ++dj)
                for (int di = -1; di <= 1 && !reached; ++di) {
                    const int ni = s.cells[ci].i + di, nj = s.cells[ci].j + dj;
                    if ((di == 0 && dj == 0) || !lat.has_cell(ni, nj)) continue;
                    const auto nc =
                        static_cast<std::size_t>(s.cell_of_grid[static_cast<std::size_t>(nj * lat.cells_x + ni)]);
                    reached = s.cells[nc].ring >= 0 && s.cells[nc].ring < ring;
                }
            if (reached) newly.push_back(static_cast<std::int32_t>(ci));
        }
        if (newly.empty()) break;
        for (std::int32_t ci : newly) s.cells[static_cast<std::size_t>(ci)].ring = ring;
        s.ring_cells.insert(s.ring_cells.end(), newly.begin(), newly.end());
        s.ring_offset.push_back(static_cast<std::int32_t>(s.ring_cells.size()));
        s.max_ring = ring;
    }

    const std::size_t corners = lat.rest.size();
    s.corner_cells.assign(corners * 4, -1);
    for (std::size_t ci = 0; ci < s.cells.size(); ++ci)
        for (int slot = 0; slot < 4; ++slot) {
            const auto id = static_cast<std::size_t>(s.cells[ci].corners[slot]);
            std::int32_t* e = &s.corner_cells[4 * id];
            while (*e >= 0) ++e;  // at most 4 cells share a corner
            *e = static_cast<std::int32_t>(4 * ci) + slot;
        }

    for (const RegistrationPin& p : pins) {  // the CPU reference's pin selection
        const float fx = (p.first.x - static_cast<float>(lat.x0)) / cell_f,
                    fy = (p.first.y - static_cast<float>(lat.y0)) / cell_f;
        if (!(fx >= 0.0f && fy >= 0.0f && std::isfinite(p.second.x) && std::isfinite(p.second.y))) continue;
        const int i = static_cast<int>(fx), j = static_cast<int>(fy);
        if (!lat.has_cell(i, j)) continue;
        s.pins.push_back({fx - static_cast<float>(i), fy - static_cast<float>(j), p.second.x, p.second.y,
                          s.cell_of_grid[static_cast<std::size_t>(j * lat.cells_x + i)], 0, 0, 0});
    }
    std::vector<std::int32_t> per_corner(corners, 0);
    for (const k::RegistrationPin& p : s.pins)
        for (int slot = 0; slot < 4; ++slot)
            ++per_corner[static_cast<std::size_t>(s.cells[static_cast<std::size_t>(p.cell)].corners[slot])];
    s.corner_pin_offset.assign(corners + 1, 0);
    for (std::size_t c = 0; c < corners; ++c) s.corner_pin_offset[c + 1] = s.corner_pin_offset[c] + per_corner[c];
    s.corner_pins.assign(2 * static_cast<std::size_t>(s.corner_pin_offset[corners]), 0);
    std::vector<std::int32_t> next(s.corner_pin_offset.begin(), s.corner_pin_offset.end() - 1);
    for (std::size_t pi = 0; pi < s.pins.size(); ++pi)
        for (int slot = 0; slot < 4; ++slot) {
            const auto id = static_cast<std::size_t>(s.cells[static_cast<std::size_t>(s.pins[pi].cell)].corners[slot]);
            const auto at = static_cast<std::size_t>(next[id]++);
            s.corner_pins[2 * at] = static_cast<std::int32_t>(pi);
            s.corner_pins[2 * at + 1] = slot;
        }

    for (const ScenePoint& r : lat.rest) s.rest.insert(s.rest.end(), {r.x, r.y});
    return s;
}

// A device buffer holding `values`, uploaded by `rec`.
template <typename T>
Buffer resident(gpu::Context& context, gpu::Recorder& rec, const std::vector<T>& values)
{
    Buffer b = gpu::storage_buffer(context, values.size() * sizeof(T));
    rec.upload(b, std::as_bytes(std::span(values)));
    return b;
}

void append(std::vector<gpu::PassTime>* pass_times, const std::vector<gpu::PassTime>& times)
{
    if (pass_times) pass_times->insert(pass_times->end(), times.begin(), times.end());
}

}  // namespace

Registration register_frames_gpu(const ImageF& source, const ImageU8& mask, const ImageF& target,
                                 const std::vector<RegistrationPin>& pins, const RegistrationParams& params,
                                 gpu::Context& context, std::vector<gpu::PassTime>* pass_times)
{
    check(source, mask, target, params);
    Registration out;
    out.lattice = build_lattice(mask, params);
    Lattice& lat = out.lattice;
    const float cell_f = static_cast<float>(lat.cell);
    const float max_distance = params.max_distance > 0.0f ? params.max_distance : 2.0f * cell_f;
    const Setup s = make_setup(lat, source, registration_support(mask, params.line_margin), pins, params);
    if (s.max_count > kRegistrationGpuMaxCellPixels)
        throw InvalidArgument("registration: the GPU path takes at most " +
                              std::to_string(kRegistrationGpuMaxCellPixels) + " line pixels per cell (a cell holds " +
                              std::to_string(s.max_count) + ")");
    // registration_match.comp's shared arrays: per pixel a vec2 and an int, MAX_SIDE^2 energies, 2 x 64
    // reduction slots, the bounding box.
    constexpr std::uint32_t match_shared =
        kRegistrationGpuMaxCellPixels * 12 +
        (2 * kRegistrationGpuMaxRadius + 1) * (2 * kRegistrationGpuMaxRadius + 1) * 4 + 64 * 8 + 16;
    const gpu::DeviceCaps& caps = context.caps();
    if (caps.max_shared_memory < match_shared)
        throw InvalidArgument("registration: the GPU path needs " + std::to_string(match_shared) +
                              " bytes of shared memory per workgroup (the device has " +
                              std::to_string(caps.max_shared_memory) + ")");
    const auto n_cells = static_cast<std::uint32_t>(s.cells.size());
    const auto n_corners = static_cast<std::uint32_t>(lat.rest.size());
    if ((n_corners + 63) / 64 > caps.max_workgroup_count[0])
        throw InvalidArgument("registration: too many lattice corners for one GPU dispatch (use a larger cell)");
    out.line_pixels = static_cast<int>(s.uv.size() / 2);

    const DistanceField field = target_field(target, params, max_distance, context, pass_times);

    k::RegistrationPush push{};
    push.cells = static_cast<std::int32_t>(n_cells);
    push.corners = static_cast<std::int32_t>(n_corners);
    push.max_ring = s.max_ring;
    push.field_width = field.w;
    push.field_height = field.h;
    push.width = mask.width();
    push.height = mask.height();
    push.outside = field.outside;
    push.prior = params.displacement_prior;
    push.empty_weight = params.empty_weight;
    push.distinct_gap = params.distinct_gap;
    push.pin_weight = params.pin_weight;
    push.x0 = lat.x0;
    push.y0 = lat.y0;
    push.cell = lat.cell;
    push.cells_x = lat.cells_x;
    push.cells_y = lat.cells_y;

    // Resident for the whole registration.
    gpu::Recorder setup(context, pass_times ? 4u : 0u);
    const Buffer field_buf = resident(context, setup, field.d);
    const Buffer cells = resident(context, setup, s.cells);
    const Buffer uv = resident(context, setup, s.uv);
    const Buffer grid = resident(context, setup, s.cell_of_grid);
    const Buffer ring_offset = resident(context, setup, s.ring_offset);
    const Buffer ring_cells = resident(context, setup, s.ring_cells);
    const Buffer corner_cells = resident(context, setup, s.corner_cells);
    const Buffer corner_pin_offset = resident(context, setup, s.corner_pin_offset);
    const Buffer corner_pins = resident(context, setup, s.corner_pins);
    const Buffer pin_buf = resident(context, setup, s.pins);
    const Buffer rest = resident(context, setup, s.rest);
    const Buffer pos = resident(context, setup, s.rest);  // the lattice starts at rest
    const Buffer distinct = resident(context, setup, std::vector<float>(n_cells, 1.0f));
    const Buffer disp = gpu::storage_buffer(context, std::size_t{n_cells} * 8);
    const Buffer prediction = gpu::storage_buffer(context, std::size_t{n_cells} * 32);
    const Buffer moved = gpu::storage_buffer(context, std::size_t{n_corners} * 4);
    const Buffer total = gpu::storage_buffer(context, 4);

    append(pass_times, setup.submit());

    const std::uint32_t match_x = std::min(n_cells, caps.max_workgroup_count[0]);
    const std::array<std::uint32_t, 3> match_groups{match_x, (n_cells + match_x - 1) / match_x, 1};
    float radius = params.initial_radius;
    int iteration = 0, level_iterations = 0;
    while (iteration < params.max_iterations) {
        ++iteration;
        gpu::Recorder rec(context, pass_times ? 8u : 0u);
        push.radius = static_cast<std::int32_t>(std::floor(radius));
        rec.dispatch(k::registration_match,
                     {Binding::buffer(field_buf, Access::read), Binding::buffer(cells, Access::read),
                      Binding::buffer(uv, Access::read), Binding::buffer(pos, Access::read),
                      Binding::buffer(disp, Access::write), Binding::buffer(distinct, Access::read_write)},
                     push, match_groups, "registration_match");
        if (s.max_ring > 0)
            rec.dispatch(k::registration_fill,
                         {Binding::buffer(cells, Access::read), Binding::buffer(grid, Access::read),
                          Binding::buffer(ring_offset, Access::read), Binding::buffer(ring_cells, Access::read),
                          Binding::buffer(disp, Access::read_write)},
                         push, {1, 1, 1}, "registration_fill");
        rec.dispatch(k::registration_fit,
                     {Binding::buffer(cells, Access::read), Binding::buffer(rest, Access::read),
                      Binding::buffer(pos, Access::read), Binding::buffer(disp, Access::read),
                      Binding::buffer(prediction, Access::write)},
                     push, gpu::groups_for(k::registration_fit, n_cells), "registration_fit");
        rec.dispatch(k::registration_corners,
                     {Binding::buffer(cells, Access::read), Binding::buffer(distinct, Access::read),
                      Binding::buffer(prediction, Access::read), Binding::buffer(corner_cells, Access::read),
                      Binding::buffer(corner_pin_offset, Access::read), Binding::buffer(corner_pins, Access::read),
                      Binding::buffer(pin_buf, Access::read), Binding::buffer(pos, Access::read_write),
                      Binding::buffer(moved, Access::write)},
                     push, gpu::groups_for(k::registration_corners, n_corners), "registration_corners");
        rec.dispatch(k::registration_movement,
                     {Binding::buffer(moved, Access::read), Binding::buffer(total, Access::write)}, push, {1, 1, 1},
                     "registration_movement");
        float moved_sum = 0.0f;
        rec.download(total, std::as_writable_bytes(std::span(&moved_sum, 1)));
        append(pass_times, rec.submit());

        const double mean_moved = static_cast<double>(moved_sum) / static_cast<double>(n_corners);
        ++level_iterations;
        if (mean_moved < static_cast<double>(params.convergence) || level_iterations >= params.iterations_per_radius) {
            radius *= 0.5f;
            level_iterations = 0;
            if (radius < 1.0f) break;
        }
    }
    out.iterations = iteration;

    // The dense deformation and the corner positions.
    gpu::Recorder last(context, pass_times ? 4u : 0u);
    std::vector<std::uint8_t> mask_bytes(mask.data().begin(), mask.data().end());
    mask_bytes.resize((mask_bytes.size() + 3) / 4 * 4, 0);
    const Buffer mask_buf = resident(context, last, mask_bytes);
    const Buffer corner_id = resident(context, last, lat.corner_id);
    const Buffer deformation = gpu::storage_buffer(context, mask.plane_size() * 2 * sizeof(float));
    last.dispatch(k::registration_deform,
                  {Binding::buffer(mask_buf, Access::read), Binding::buffer(grid, Access::read),
                   Binding::buffer(corner_id, Access::read), Binding::buffer(pos, Access::read),
                   Binding::buffer(deformation, Access::write)},
                  push,
                  gpu::groups_for(k::registration_deform, static_cast<std::uint32_t>(mask.width()),
                                  static_cast<std::uint32_t>(mask.height())),
                  "registration_deform");
    std::vector<float> positions(s.rest.size());
    out.deformation = ImageF(mask.width(), mask.height(), 2);
    last.download(pos, std::as_writable_bytes(std::span(positions)));
    last.download(deformation, std::as_writable_bytes(out.deformation.data()));
    append(pass_times, last.submit());

    for (std::size_t c = 0; c < lat.position.size(); ++c) lat.position[c] = {positions[2 * c], positions[2 * c + 1]};
    double energy = 0.0;
    for (const k::RegistrationCell& c : s.cells) {
        const std::array<ScenePoint, 4> q{
            lat.position[static_cast<std::size_t>(c.corners[0])], lat.position[static_cast<std::size_t>(c.corners[1])],
            lat.position[static_cast<std::size_t>(c.corners[2])], lat.position[static_cast<std::size_t>(c.corners[3])]};
        for (std::int32_t p = c.first; p < c.first + c.count; ++p) {
            const float u = s.uv[2 * static_cast<std::size_t>(p)], v = s.uv[2 * static_cast<std::size_t>(p) + 1];
            const float wa = (1 - u) * (1 - v), wb = u * (1 - v), wc = (1 - u) * v, wd = u * v;
            energy += static_cast<double>(field.bilinear(wa * q[0].x + wb * q[1].x + wc * q[2].x + wd * q[3].x,
                                                         wa * q[0].y + wb * q[1].y + wc * q[2].y + wd * q[3].y));
        }
    }
    out.final_energy = energy;
    return out;
}

Registration register_frames(const ImageF& source, const ImageU8& mask, const ImageF& target,
                             const std::vector<RegistrationPin>& pins, const RegistrationParams& params,
                             const ops::Exec& exec)
{
    if (exec.backend == ops::Backend::cpu) return register_frames_cpu(source, mask, target, pins, params);
    if (!exec.context) throw InvalidArgument("registration: GPU backend requested without a Vulkan context");
    return register_frames_gpu(source, mask, target, pins, params, *exec.context, exec.pass_times);
}

}  // namespace celkit::track
