// As-rigid-as-possible image registration of consecutive frames (Sykora, Dingliana & Collins 2009,
// "As-rigid-as-possible image registration for hand-drawn cartoon animations"; the registration step of
// TexToons): a square lattice embedded over a painted region of the source frame is deformed so that
// the source's line pixels land on the target's lines, while every lattice cell stays as rigid as
// possible.
//
// Coordinates are continuous pixel coordinates as in scene files: origin at the top-left corner of the
// image, x right, y down; pixel (x, y) covers [x, x+1) x [y, y+1) and its centre is (x + 0.5, y + 0.5).
//
// The algorithm (CPU reference, register_frames_cpu):
// - Lattice: cells of `cell` px over the bounding box of the support, the mask dilated by `line_margin`
//   px (so that the outline of a region painted without its lines is part of its cells); the cells that
//   hold a support pixel are kept; neighbouring cells share corners. Cells are bilinear patches of their
//   4 corners.
// - Matching energy of a cell for a trial displacement d: the sum over its source line pixels
//   (intensity < line_threshold, within the support) of D(p' + d), D the exact EDT of the target's line
//   pixels clamped to `max_distance` (default 2 * cell; outside the target D = outside_distance) and p'
//   the pixel centre carried by the cell's current bilinear patch; plus a weak prior
//   displacement_prior * n * |d|^2 against sliding along lines where the data cannot tell (aperture).
// - One iteration: per cell, block matching: every integer d in [-floor(r), floor(r)]^2 (D read at the
//   nearest pixel; exact ties go to the shortest d), then a sub-pixel pattern search on the bilinear
//   energy (steps 1/2, 1/4, 1/8 px; a move must lower the energy, so an exact match stays exact). Cells
//   without line pixels take the mean displacement of their matched 8-neighbours (breadth first; 0 in
//   a component without any line pixel). Then the ARAP step: per cell the rigid transform (2D
//   Procrustes: rotation + translation, no scale) that best maps its 4 rest corners onto its displaced
//   current corners; every corner becomes the weighted mean of its cells' rigid predictions. A cell's
//   weight is clamp(n / cell, empty_weight, 1) times its distinctiveness: (best energy among d at least
//   3 px (Chebyshev) from the best - best energy) / n / distinct_gap, clamped to [empty_weight, 1],
//   measured while r >= 3 (periodic hatching and straight lines give ~0, so distinct neighbours decide).
// - Pins: the rigid prediction of the cell holding `from` is translated so that it carries `from` to
//   `to` exactly, and that prediction enters the averaging of the cell's 4 corners with weight
//   pin_weight (besides the cell's own prediction). So a pin is soft, but with the default weight 100 the
//   interpolated position of `from` ends within a few percent of the residual of `to`. Pins whose `from`
//   lies outside the kept cells are ignored (per-region callers may pass every pin).
// - Schedule: r starts at initial_radius; after an iteration whose mean corner movement is below
//   `convergence` px, or after iterations_per_radius iterations at one r, r halves; stop when r < 1 or
//   after max_iterations.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "celkit/core/image.hpp"
#include "celkit/core/scene.hpp"
#include "celkit/ops/backend.hpp"

namespace celkit::track {

struct RegistrationParams {
    int cell = 16;                 // lattice cell size, px (>= 2)
    int max_iterations = 30;       // block matching + ARAP iterations (>= 1)
    float initial_radius = 16.0f;  // block-matching search radius of the first iteration, px (>= 0)
    float convergence = 0.1f;      // mean corner movement (px) below which the radius halves
    // ... or after this many iterations at one radius: the discrete matches of aperture-limited and
    // conflicting cells keep the lattice jittering by ~0.1-0.2 px on busy frames (>= 1).
    int iterations_per_radius = 6;
    float line_threshold = 0.5f;  // line pixels: intensity < threshold (source and target)
    float max_distance = 0.0f;    // clamp of the target's distance field, px; <= 0: 2 * cell
    // Matching cost of a line pixel carried outside the target, px (>= 0, at most max_distance). The
    // target's lines there are unknown, so the default is the optimistic 0: a region may leave the frame
    // (any positive cost holds the part that leaves back and folds its cells); the displacement prior
    // keeps cells from drifting out for nothing.
    float outside_distance = 0.0f;
    int line_margin = 2;        // support = mask dilated by this many px (>= 0)
    float empty_weight = 0.1f;  // lowest averaging weight of a cell (no line pixels, indistinct match), in (0, 1]
    float pin_weight = 100.0f;  // averaging weight of a pinned cell's prediction (> 0)
    // Weak prior on a cell's displacement per iteration: + displacement_prior * line pixels * |d|^2
    // (px^-1), so cells do not slide along their lines where the data cannot tell (>= 0).
    float displacement_prior = 0.01f;
    // A cell's averaging weight also scales with the distinctiveness of its match: (energy of the best
    // displacement >= 3 px away - best energy) / line pixels / distinct_gap, clamped to [empty_weight, 1] (> 0).
    float distinct_gap = 1.0f;
};

// The deformed lattice. Grid cell (i, j), 0 <= i < cells_x, 0 <= j < cells_y, covers the rest square
// [x0 + i*cell, x0 + (i+1)*cell) x [y0 + j*cell, y0 + (j+1)*cell); grid corner (i, j), 0 <= i <= cells_x,
// 0 <= j <= cells_y, rests at (x0 + i*cell, y0 + j*cell).
struct Lattice {
    int cell = 16;
    int x0 = 0, y0 = 0;  // rest position of grid corner (0, 0), integer px
    int cells_x = 0, cells_y = 0;
    std::vector<std::uint8_t> kept;       // per grid cell (j * cells_x + i): 1 when the cell is part of the lattice
    std::vector<std::int32_t> corner_id;  // per grid corner (j * (cells_x + 1) + i): index into rest/position, or -1
    std::vector<ScenePoint> rest;         // per lattice corner: rest position in the source
    std::vector<ScenePoint> position;     // per lattice corner: deformed position in the target

    bool has_cell(int i, int j) const
    {
        return i >= 0 && j >= 0 && i < cells_x && j < cells_y && kept[static_cast<std::size_t>(j * cells_x + i)];
    }
    // Index into rest/position of grid corner (i, j) (-1 when no kept cell uses it).
    std::int32_t corner(int i, int j) const { return corner_id[static_cast<std::size_t>(j * (cells_x + 1) + i)]; }
    // The deformed position of the source point p: bilinear in its cell's corners; NaN when p lies in no
    // kept cell.
    ScenePoint map(ScenePoint p) const;
};

struct Registration {
    // Same size as the source, 2 channels (x, y): for every mask pixel the position of its centre in the
    // target (may lie outside the target); NaN outside the mask.
    ImageF deformation;
    Lattice lattice;
    int iterations = 0;  // iterations run
    double final_energy =
        0.0;              // sum over line pixels of the clamped target distance at their final position (bilinear)
    int line_pixels = 0;  // source line pixels used by the matching
    double mean_line_distance() const { return line_pixels ? final_energy / line_pixels : 0.0; }
};

using RegistrationPin = std::pair<ScenePoint, ScenePoint>;  // (from in the source, to in the target)

// source, target: grey line art (1 channel, values in [0, 1], lines dark); target may have another size.
// mask: 1 channel, the source's size, non-zero = the region to register (several components are fine).
// InvalidArgument for bad sizes/channels, an empty mask or parameters out of range.
Registration register_frames_cpu(const ImageF& source, const ImageU8& mask, const ImageF& target,
                                 const std::vector<RegistrationPin>& pins, const RegistrationParams& params);

// The same algorithm on the GPU (track/registration_gpu.cpp, shaders/registration_*.comp): block matching
// (one workgroup per cell), empty-cell fill, Procrustes fits, corner averaging, the movement reduction
// and the dense deformation run as compute shaders on buffers resident for the whole registration, one
// submit per iteration (the radius schedule reads the 4-byte movement sum on the host). The target's
// distance field is the GPU exact EDT; the lattice, the per-cell line pixel lists and final_energy are
// computed on the host. Matches the CPU reference up to float rounding (the block-matching energies are
// bit-identical; the sub-pixel sums run in another order, sqrt and division are the device's): corners
// within 1e-4 px on the 200x160 test scenes, max 0.16 px / mean 0.003 px on the 720x576 bend (a
// sub-pixel step decided the other way in one region), tested against 0.25 / 0.05 px.
// Limits of the GPU path: floor(initial_radius) <= kRegistrationGpuMaxRadius and at most
// kRegistrationGpuMaxCellPixels line pixels per cell (so cell <= 32 always works); InvalidArgument
// otherwise, as for the CPU path's input checks.
inline constexpr int kRegistrationGpuMaxRadius = 24;
inline constexpr int kRegistrationGpuMaxCellPixels = 1024;
Registration register_frames_gpu(const ImageF& source, const ImageU8& mask, const ImageF& target,
                                 const std::vector<RegistrationPin>& pins, const RegistrationParams& params,
                                 gpu::Context& context, std::vector<gpu::PassTime>* pass_times = nullptr);
// register_frames_cpu or register_frames_gpu by exec.backend (GPU pass times go to exec.pass_times).
Registration register_frames(const ImageF& source, const ImageU8& mask, const ImageF& target,
                             const std::vector<RegistrationPin>& pins, const RegistrationParams& params,
                             const ops::Exec& exec);

// Shared by the CPU and GPU paths.
// The rest lattice of the support (mask dilated by params.line_margin): positions = rest.
// InvalidArgument naming the input or parameter that is out of range.
void check_registration_inputs(const ImageF& source, const ImageU8& mask, const ImageF& target, const RegistrationParams& params);
Lattice build_lattice(const ImageU8& mask, const RegistrationParams& params);
// The dense deformation of the mask pixels from the lattice's positions (NaN outside the mask).
ImageF dense_deformation(const Lattice& lattice, const ImageU8& mask);
// The support: mask dilated by `margin` px (Euclidean), 1 channel, 0/1.
ImageU8 registration_support(const ImageU8& mask, int margin);

}  // namespace celkit::track
