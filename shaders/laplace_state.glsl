// The scalar state of the GPU conjugate-gradient iteration (LaplaceState in laplace_kernels.hpp).
struct LaplaceState {
    vec4 rz;         // r . z of the current conjugate-gradient iteration, per channel
    vec4 alpha, beta;
    vec4 rr;         // latest r . r
    vec4 rr0;        // r . r at the start of the current inner solve
    vec4 cnorm;      // c . c (right-hand side with Dirichlet values moved in)
    vec4 threshold;  // stop when rr <= threshold
    uvec4 running;   // channel still iterating
    uvec4 counters;  // x: iterations of the current inner solve
};
