// Workgroup sums of two vec4 slots for the Laplace kernels' dot products: subgroup adds, then one
// shared-memory pass. Every invocation of the workgroup must call it (no early returns before).
#extension GL_KHR_shader_subgroup_arithmetic : require

shared vec4 reduce_a[64], reduce_b[64];

// Writes the workgroup's sums to partials[2 * group] and partials[2 * group + 1].
#define WRITE_GROUP_SUMS(partials, a, b)                                                               \
    {                                                                                                \
        const vec4 sa = subgroupAdd(a), sb = subgroupAdd(b);                                         \
        if (subgroupElect()) {                                                                       \
            reduce_a[gl_SubgroupID] = sa;                                                            \
            reduce_b[gl_SubgroupID] = sb;                                                            \
        }                                                                                            \
        barrier();                                                                                   \
        if (gl_LocalInvocationIndex == 0) {                                                          \
            vec4 ta = vec4(0.0), tb = vec4(0.0);                                                     \
            for (uint s = 0; s < gl_NumSubgroups; ++s) {                                             \
                ta += reduce_a[s];                                                                   \
                tb += reduce_b[s];                                                                   \
            }                                                                                        \
            const uint group = gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x;             \
            partials[2 * group] = ta;                                                                \
            partials[2 * group + 1] = tb;                                                            \
        }                                                                                            \
    }
