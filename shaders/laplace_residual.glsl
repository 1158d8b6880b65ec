// r = c - A x on level 0 with partial sums of r . r per workgroup (slot 0; slot 1 = 0), in the
// arithmetic type ACC; X_TYPE is the storage type of x. Included by laplace_residual*.comp.
#include "laplace_common.glsl"
#include "laplace_reduce.glsl"

layout(std430, set = 0, binding = 0) readonly buffer W4 { vec4 w4[]; };
layout(std430, set = 0, binding = 1) readonly buffer Sink { float sink[]; };
layout(std430, set = 0, binding = 2) readonly buffer C { float cvec[]; };
layout(std430, set = 0, binding = 3) readonly buffer X { X_TYPE xv[]; };
layout(std430, set = 0, binding = 4) writeonly buffer R { float r[]; };
layout(std430, set = 0, binding = 5) writeonly buffer Partials { vec4 partials[]; };

void main()
{
    const int y = int(gl_GlobalInvocationID.y), x0 = block_first(), dx = block_stride();
    const int n = pc.width * pc.height;
    vec4 rr = vec4(0.0);
    const int x1 = y < pc.height ? min(x0 + BLOCK * dx, pc.width) : 0;
    for (int x = x0; x < x1; x += dx) {
        const int i = y * pc.width + x;
        const float s = sink[i];
        const vec4 wf = w4[i];
        const ACC w0 = ACC(wf.x), w1 = ACC(wf.y), w2 = ACC(wf.z), w3 = ACC(wf.w);
        const ACC d = w0 + w1 + w2 + w3 + ACC(max(s, 0.0));
        const ivec4 nb = neighbours(x, y, pc.width, pc.height);
        [[unroll]] for (int c = 0; c < 4; ++c) {
            if (c >= pc.channels) break;
            const int o = c * n;
            float ri = 0.0;
            if (s >= 0.0) {
                const ACC ax = d * ACC(xv[o + i]) - w0 * ACC(xv[o + nb.x]) - w1 * ACC(xv[o + nb.y]) -
                               w2 * ACC(xv[o + nb.z]) - w3 * ACC(xv[o + nb.w]);
                ri = float(ACC(cvec[o + i]) - ax);
            }
            r[o + i] = ri;
            rr[c] += ri * ri;
        }
    }
    WRITE_GROUP_SUMS(partials, rr, vec4(0.0))
}
