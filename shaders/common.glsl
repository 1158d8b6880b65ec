// Shared by every celkit kernel: workgroup size from specialisation constants 0-2 (set by the kernel
// declaration on the C++ side), clamp-to-edge index helpers and the block size of the filter passes
// (kRowBlock / kColBlock in kernels.hpp must match).

layout(local_size_x_id = 0, local_size_y_id = 1, local_size_z_id = 2) in;

int clamp_index(int i, int n) { return clamp(i, 0, n - 1); }

// Consecutive outputs per invocation of the filter passes: along x in the rows passes, along y in the
// blocked column passes (the *_wide kernels).
const int ROW_BLOCK = 32;
const int COL_BLOCK = 16;

// Window of the streaming column passes (conv_cols, log_cols): 2r+1 <= STREAM_TAPS, i.e. radius <= 8
// (kStreamColumnRadius in kernels.hpp); larger kernels use the *_wide passes.
const int STREAM_TAPS = 17;

// Rows of the filters' intermediate images are padded to whole vec4s (the rows passes store vec4s).
int padded_vec4s(int width) { return (width + 3) / 4; }

// Rows per invocation of a streaming pass: the dispatch's y extent spreads `rows` over its invocations.
int stream_run(int rows) { return (rows + int(gl_NumWorkGroups.y * gl_WorkGroupSize.y) - 1) / int(gl_NumWorkGroups.y * gl_WorkGroupSize.y); }
