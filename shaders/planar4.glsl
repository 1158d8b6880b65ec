// Four consecutive pixels per lane over planar images (gpu/gpu_image.hpp: channel c at element c*W*H),
// the buffers declared as vec4 (or ivec4) arrays. llvmpipe runs each storage-buffer access as a loop
// over its SIMD lanes whatever its width, so one vec4 access for four pixels moves four times the
// bytes of a scalar one; on a GPU the lanes' vec4s are coalesced as well.
// A lane owns elements e .. e+n-1 (n = 4 but at the end of a plane). The kernel's aligned variant
// (specialisation constant 3, chosen by the host when W is a multiple of 4: every plane and every row
// then starts on a vec4 and n is 4) makes that one vec4 access; the general one an access per element,
// so no lane touches an element it does not own (stores) or one past the buffer (loads). A
// specialisation constant, not a uniform branch: llvmpipe runs both sides of any branch it cannot
// fold (the general path's accesses cost 40% more in the composite even where masked off).
//
//   PLANAR4_LOAD(vec4, nxy)    defines vec4 nxy_load4(int e, int n)
//   PLANAR4_STORE(vec4, uv)    defines void uv_store4(int e, int n, vec4 v)

layout(constant_id = 3) const bool PLANAR4_ALIGNED = false;

#define PLANAR4_LOAD(V, B)                                         \
    V B##_load4(int e, int n)                        \
    {                                                              \
        if (PLANAR4_ALIGNED) return B[e >> 2];                             \
        V v = V(0);                                                \
        if (n > 0) v.x = B[e >> 2][e & 3];                         \
        if (n > 1) v.y = B[(e + 1) >> 2][(e + 1) & 3];             \
        if (n > 2) v.z = B[(e + 2) >> 2][(e + 2) & 3];             \
        if (n > 3) v.w = B[(e + 3) >> 2][(e + 3) & 3];             \
        return v;                                                  \
    }

#define PLANAR4_STORE(V, B)                                        \
    void B##_store4(int e, int n, V v)               \
    {                                                              \
        if (PLANAR4_ALIGNED) {                                             \
            B[e >> 2] = v;                                         \
            return;                                                \
        }                                                          \
        if (n > 0) B[e >> 2][e & 3] = v.x;                         \
        if (n > 1) B[(e + 1) >> 2][(e + 1) & 3] = v.y;             \
        if (n > 2) B[(e + 2) >> 2][(e + 2) & 3] = v.z;             \
        if (n > 3) B[(e + 3) >> 2][(e + 3) & 3] = v.w;             \
    }

// The lane's first pixel (a multiple of 4) in a 1-D dispatch of gpu::linear_groups(kernel, pixels, 4)
// workgroups (spread over y past 65535 groups), and its pixel count n (<= 0: none).
int planar4_lane() { return int((gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x) * gl_WorkGroupSize.x + gl_LocalInvocationID.x); }
int planar4_first() { return 4 * planar4_lane(); }
int planar4_count(int first, int pixels) { return min(4, pixels - first); }
