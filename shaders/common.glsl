// Shared by every celkit kernel: workgroup size from specialisation constants 0-2 (set by the kernel
// declaration on the C++ side), clamp-to-edge index helpers and the block size of the filter passes
// (kRowBlock / kColBlock in kernels.hpp must match).

layout(local_size_x_id = 0, local_size_y_id = 1, local_size_z_id = 2) in;

int clamp_index(int i, int n) { return clamp(i, 0, n - 1); }

// Consecutive outputs per invocation of the filter passes: along x in the rows passes, along y in the
// column passes.
const int ROW_BLOCK = 16;
const int COL_BLOCK = 16;
