// The sliding window of rows that a coarse level's V-cycle kernels walk down their lane
// (laplace_pre9.glsl, laplace_post9.glsl): slot i holds row t - STAGES - 1 + i of the stencil, b and x,
// so slots 0 .. SLOTS - 1 are rows t - STAGES - 1 .. t. Needs laplace_pipe9.glsl and CHANNELS.
#ifndef CELKIT_LAPLACE_WINDOW9_GLSL
#define CELKIT_LAPLACE_WINDOW9_GLSL

const int SLOTS = STAGES + 2;
Row9 rs[SLOTS];
vec4 bv[SLOTS][CHANNELS];
vec4 xs[SLOTS][CHANNELS];

void window_clear()
{
    [[unroll]] for (int i = 0; i < SLOTS; ++i) {
        rs[i] = empty_row9();
        [[unroll]] for (int c = 0; c < CHANNELS; ++c) bv[i][c] = xs[i][c] = vec4(0.0);
    }
}

// Moves every row one slot up; the last slot is then free for row t.
void window_shift()
{
    [[unroll]] for (int i = 0; i + 1 < SLOTS; ++i) {
        rs[i] = rs[i + 1];
        [[unroll]] for (int c = 0; c < CHANNELS; ++c) bv[i][c] = bv[i + 1][c], xs[i][c] = xs[i + 1][c];
    }
}

#endif
