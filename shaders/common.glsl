// Shared by every celkit kernel: workgroup size from specialisation constants 0-2 (set by the kernel
// declaration on the C++ side) and clamp-to-edge index helpers.

layout(local_size_x_id = 0, local_size_y_id = 1, local_size_z_id = 2) in;

int clamp_index(int i, int n) { return clamp(i, 0, n - 1); }
